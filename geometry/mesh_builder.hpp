// Small helpers shared by the screw and housing generators: a vertex/triangle
// list whose triangles are oriented by an expected outward direction, strip
// zippers and a convex-loop filler.  Internal to geometry/.
#pragma once

#include <array>
#include <vector>

#include "dem/trimesh.hpp"
#include "dem/vec3.hpp"

namespace augur::geometry::detail {

struct MeshBuilder {
  std::vector<Vec3> v;
  std::vector<std::array<int, 3>> t;

  int add(const Vec3& p) {
    v.push_back(p);
    return static_cast<int>(v.size()) - 1;
  }
  // triangle oriented so that its normal points along `out`
  void tri(int a, int b, int c, const Vec3& out);
  // quad a-b-c-d (a loop), split along the shorter diagonal
  void quad(int a, int b, int c, int d, const Vec3& out);
  // strip between two open polylines (same direction); `z` gives the ordering coordinate
  // of each vertex (monotone along each side); out(centroid) is the outward direction
  template <class OutFn, class KeyFn>
  void zip_open(const std::vector<int>& A, const std::vector<int>& B, KeyFn key, OutFn out) {
    std::size_t i = 0, j = 0;
    while (i + 1 < A.size() || j + 1 < B.size()) {
      const bool adv_a = (j + 1 >= B.size()) || (i + 1 < A.size() && key(A[i + 1]) <= key(B[j + 1]));
      if (adv_a) {
        tri3(A[i], A[i + 1], B[j], out);
        ++i;
      } else {
        tri3(A[i], B[j + 1], B[j], out);
        ++j;
      }
    }
  }
  // strip between two closed loops ordered by increasing parameter u in [0, 1)
  template <class OutFn>
  void zip_closed(const std::vector<int>& A, const std::vector<double>& uA, const std::vector<int>& B,
                  const std::vector<double>& uB, OutFn out) {
    const std::size_t a = A.size(), b = B.size();
    std::size_t i = 0, j = 0;
    while (i < a || j < b) {
      const double na = i + 1 < a ? uA[i + 1] : 1.0 + uA[0];
      const double nb = j + 1 < b ? uB[j + 1] : 1.0 + uB[0];
      if (j == b || (i < a && na <= nb)) {
        tri3(A[i % a], A[(i + 1) % a], B[j % b], out);
        ++i;
      } else {
        tri3(A[i % a], B[(j + 1) % b], B[j % b], out);
        ++j;
      }
    }
  }
  template <class OutFn>
  void tri3(int a, int b, int c, OutFn out) {
    tri(a, b, c, out((1.0 / 3.0) * (v[a] + v[b] + v[c])));
  }
  // fills a convex planar loop (boundary vertex ids, in order) with rings towards `center`;
  // `normal` is the outward normal of the filled face
  void fill_convex_loop(const std::vector<int>& loop, const Vec3& center, const Vec3& normal, double target_edge);

  dem::TriMesh finish() { return dem::TriMesh(std::move(v), std::move(t)); }
};

// reverses a closed loop if its parameter u (in [0, 1), wrapping) descends, then
// rotates it to start at the smallest u
void ascending_loop(std::vector<int>& ids, std::vector<double>& u);

// orthonormal e1, e2 with e1 x e2 = e3
void frame_from_axis(const Vec3& e3, Vec3& e1, Vec3& e2);

}  // namespace augur::geometry::detail
