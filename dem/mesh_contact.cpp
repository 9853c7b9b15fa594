#include "dem/mesh_contact.hpp"

#include <algorithm>

namespace augur::dem {

namespace {

// index of triangle t among the candidates, or -1
int find(const std::int32_t* tris, int n, int t) {
  const std::int32_t* p = std::lower_bound(tris, tris + n, t);
  return (p != tris + n && *p == t) ? static_cast<int>(p - tris) : -1;
}

// true if every triangle in [first, last) is a candidate whose closest point is
// the same feature (edge or vertex id `id`), and `self` is the smallest of them
bool shared_feature_is_minimum(const TriMesh& mesh, const std::int32_t* tris, int n, const ClosestPoint* cps,
                               const int* first, const int* last, int self, Feature feature, int id) {
  for (const int* p = first; p != last; ++p) {
    const int t = *p;
    if (t == self) continue;
    const int k = find(tris, n, t);
    if (k < 0) continue;  // farther than the candidate cut-off, so not touching this feature
    const ClosestPoint& o = cps[k];
    if (o.feature != feature) return false;
    const int oid = feature == Feature::edge ? mesh.edge_id(t, o.local) : mesh.vertex_id(t, o.local);
    if (oid != id) return false;
    if (t < self) return false;  // counted by the smaller triangle
  }
  return true;
}

}  // namespace

int resolve_mesh_contacts(const TriMesh& mesh, const Vec3& c_B, double radius, const std::int32_t* tris, int n,
                          ClosestPoint* cps, std::uint8_t* accepted) {
  const double r2 = radius * radius;
  for (int k = 0; k < n; ++k) {
    const int t = tris[k];
    cps[k] = closest_point_on_triangle(c_B, mesh.vertex(t, 0), mesh.vertex(t, 1), mesh.vertex(t, 2));
  }
  int count = 0;
  for (int k = 0; k < n; ++k) {
    accepted[k] = 0;
    const ClosestPoint& cp = cps[k];
    if (!(cp.dist2 < r2)) continue;
    const int t = tris[k];
    bool ok = true;
    if (cp.feature == Feature::edge) {
      const int e = mesh.edge_id(t, cp.local);
      const auto [b, end] = mesh.edge_triangles(e);
      ok = shared_feature_is_minimum(mesh, tris, n, cps, b, end, t, Feature::edge, e);
    } else if (cp.feature == Feature::vertex) {
      const int v = mesh.vertex_id(t, cp.local);
      const auto [b, end] = mesh.vertex_triangles(v);
      ok = shared_feature_is_minimum(mesh, tris, n, cps, b, end, t, Feature::vertex, v);
    }
    if (ok) {
      accepted[k] = 1;
      ++count;
    }
  }
  return count;
}

}  // namespace augur::dem
