// Triangle surface meshes for walls: topology, checks, closest-point queries.
//
// A mesh is stored in its body frame (metres).  Topology is derived once:
// every edge and vertex gets an id and the list of triangles that share it,
// so a sphere touching a shared edge or vertex is resolved to one contact
// (see `closest_point` and dem/walls.cpp).
#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include "dem/vec3.hpp"

namespace augur::dem {

// Which part of a triangle a closest point lies on.
enum class Feature : std::uint8_t { face, edge, vertex };

struct ClosestPoint {
  Vec3 point;        // closest point on the triangle
  double dist2 = 0;  // squared distance to the query point
  Feature feature = Feature::face;
  int local = 0;     // edge k = (v_k, v_{k+1}) or vertex k of the triangle
};

// Closest point on triangle (a, b, c) to p.  The face is chosen only when the
// projection lies strictly inside; on or outside an edge the nearest edge or
// vertex is reported, so neighbouring triangles agree on shared features.
// (inline: the contact kernels inline it into each instruction-set clone, dem/isa.hpp)
inline ClosestPoint closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const Vec3 n = cross(ab, ac);
  const double n2 = norm2(n);
  // barycentric coordinates of the projection of p on the plane
  const double wc = dot(cross(ab, ap), n);
  const double wb = dot(cross(ap, ac), n);
  const double wa = n2 - wb - wc;
  if (wa > 0 && wb > 0 && wc > 0) {
    const Vec3 q = p - (dot(ap, n) / n2) * n;
    return {q, norm2(p - q), Feature::face, 0};
  }
  // outside or on the boundary: nearest of the three edges
  const Vec3* v[3] = {&a, &b, &c};
  ClosestPoint best;
  best.dist2 = INFINITY;
  for (int k = 0; k < 3; ++k) {
    const Vec3& s0 = *v[k];
    const Vec3 e = *v[(k + 1) % 3] - s0;
    const double e2 = norm2(e);
    double t = e2 > 0 ? dot(p - s0, e) / e2 : 0.0;
    Feature f = Feature::edge;
    int local = k;
    if (t <= 0) { t = 0; f = Feature::vertex; }
    else if (t >= 1) { t = 1; f = Feature::vertex; local = (k + 1) % 3; }
    const Vec3 q = s0 + t * e;
    const double d2 = norm2(p - q);
    if (d2 < best.dist2) best = {q, d2, f, local};
  }
  return best;
}

struct MeshIssue {
  std::string what;  // e.g. "degenerate triangle"
  int triangle = -1;
};

class TriMesh {
 public:
  TriMesh() = default;
  // Builds topology and the query grid; `check` lists problems (empty if none).
  TriMesh(std::vector<Vec3> vertices, std::vector<std::array<int, 3>> triangles);

  const std::vector<Vec3>& vertices() const { return vertices_; }
  const std::vector<std::array<int, 3>>& triangles() const { return tris_; }
  std::size_t num_triangles() const { return tris_.size(); }
  Vec3 vertex(int t, int k) const { return vertices_[static_cast<std::size_t>(tris_[static_cast<std::size_t>(t)][k])]; }

  // ids of edge k and vertex k of triangle t
  int edge_id(int t, int k) const { return tri_edges_[static_cast<std::size_t>(t)][k]; }
  int vertex_id(int t, int k) const { return tris_[static_cast<std::size_t>(t)][k]; }
  // triangles sharing an edge / a vertex
  std::pair<const int*, const int*> edge_triangles(int e) const {
    return {edge_tris_.data() + edge_off_[e], edge_tris_.data() + edge_off_[e + 1]};
  }
  std::pair<const int*, const int*> vertex_triangles(int v) const {
    return {vert_tris_.data() + vert_off_[v], vert_tris_.data() + vert_off_[v + 1]};
  }

  Vec3 bounds_lo() const { return lo_; }
  Vec3 bounds_hi() const { return hi_; }
  double mean_edge_length() const { return mean_edge_; }
  double max_edge_length() const { return max_edge_; }
  double min_edge_length() const { return min_edge_; }
  int num_edges() const { return static_cast<int>(edge_off_.size()) - 1; }
  int num_open_edges() const { return open_edges_; }

  // A closed mesh (no issues, every edge shared by exactly two triangles) bounds
  // a solid and has a side: the particles live where its triangles' normals point
  // (right-handed winding), the other side is the solid.  An open mesh is a sheet
  // with two usable sides (unsigned distance).
  bool closed() const { return closed_; }
  // signed volume enclosed (divergence theorem; > 0: normals point out of the solid), closed meshes only
  double enclosed_volume_m3() const { return volume_; }
  // Which side of a closed mesh p lies on, given cp, the closest point of triangle t
  // to p and the nearest point of the whole surface: > 0 on the particles' side,
  // < 0 in the solid (the sign of (p - cp) . the feature's pseudo-normal: the face
  // normal, the sum of an edge's two face normals, the angle-weighted normal of
  // a vertex; Baerentzen & Aanaes 2005, exact for the nearest point of a closed
  // manifold).  0 for an open mesh.
  double side(int t, const ClosestPoint& cp, const Vec3& p) const;
  // true if p lies in the solid of a closed mesh (false for an open one): the
  // side of the nearest surface point, found by a growing search.  With inward
  // normals (a container, enclosed volume < 0) the solid is all that lies outside.
  bool in_solid(const Vec3& p) const;

  // Problems that make the mesh unusable as a wall (degenerate or
  // inconsistently wound triangles, bad indices, non-finite coordinates).
  const std::vector<MeshIssue>& issues() const { return issues_; }

  // Signed distance from p to the plane of triangle t (0 for a degenerate
  // triangle); its magnitude never exceeds the distance to the triangle.
  double plane_distance(int t, const Vec3& p) const {
    const std::array<double, 4>& q = planes_[static_cast<std::size_t>(t)];
    return q[0] * p.x + q[1] * p.y + q[2] * p.z - q[3];
  }

  // Triangles whose distance to p is below r (appended to out, ascending, unique).
  void triangles_near(const Vec3& p, double r, std::vector<int>& out) const;

  // Transforms vertices by a uniform scale (unit conversion) and rebuilds.
  void scale(double s);

 private:
  void build();
  std::vector<Vec3> vertices_;
  std::vector<std::array<int, 3>> tris_;
  std::vector<std::array<int, 3>> tri_edges_;
  std::vector<int> edge_off_, edge_tris_;  // CSR: triangles of each edge
  std::vector<int> vert_off_, vert_tris_;  // CSR: triangles of each vertex
  std::vector<std::array<double, 4>> planes_;  // unit normal, offset (per triangle)
  std::vector<MeshIssue> issues_;
  Vec3 lo_, hi_;
  double mean_edge_ = 0, max_edge_ = 0, min_edge_ = 0;
  int open_edges_ = 0;
  bool closed_ = false;
  double volume_ = 0;
  std::vector<Vec3> edge_normal_, vertex_normal_;  // pseudo-normals (closed meshes only)
  // uniform grid over the bounds: triangles overlapping each cell (CSR)
  Vec3 grid_lo_;
  double cell_ = 1;
  int gn_[3] = {1, 1, 1};
  std::vector<int> cell_off_, cell_tris_;
};

// Loads STL, OBJ, PLY, ... through assimp; coordinates are multiplied by
// unit_scale (file units -> metres).  Throws std::runtime_error naming the
// file on failure.
TriMesh load_mesh(const std::string& path, double unit_scale);

}  // namespace augur::dem
