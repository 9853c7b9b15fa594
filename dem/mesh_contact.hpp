// One contact per touching surface patch of a triangle mesh.
//
// A sphere near a mesh sees each nearby triangle's closest point.  Where
// triangles meet, several of them report the same shared edge or vertex; and
// on a flat or convex patch, a neighbour's closest point lies on its border
// although the sphere is really touching the face beside it.  The rule used
// here keeps exactly the local minima of the distance from the centre to the
// surface:
//   face   closest point inside a triangle: always a contact;
//   edge   a contact only if every triangle sharing the edge also has its
//          closest point on that edge (a convex ridge), counted once;
//   vertex a contact only if every triangle sharing the vertex has its
//          closest point at that vertex (a convex corner), counted once.
// A sphere resting on a triangulated plane therefore has one contact wherever
// it sits, with the plane's normal and overlap, and a sphere hitting an edge
// or vertex of a flat patch rebounds as from the plane.
//   smooth of the contacts kept, one whose normal is within the wall's
//          smooth angle (default 30 deg) of a nearer one's is dropped: both touch one smooth surface,
//          the facets of a triangulated concave curve (a trough, a drum's inside).
// Why: at a shallow concave crease of bend phi, the second facet's closest
// point enters its face while the sphere is still at depth ~delta in the
// first, so counting both made a second contact appear (and vanish) with a
// finite overlap as the sphere crossed that border: a jump of the elastic
// energy, made each time a particle slid across a crease (the screw
// conveyor's energy residual grew with the housing's triangle count:
// +2 % / -9 % / -26 % of its input at 16 / 8 / 4 mm triangle edges, turned
// at a set speed without rolling resistance, Rayleigh fraction 0.1).  Keeping only the
// nearest switches where the two are equidistant: the overlap and the energy
// are continuous, the normal turns by phi.  A sharper crease keeps a contact
// per face: there the second contact starts at zero overlap for any overlap
// below R (1 - cos phi), 13 % of R at 30 deg (a flight on its shaft at 90 deg,
// a box corner).
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "dem/trimesh.hpp"

namespace augur::dem {

namespace mesh_contact_detail {
// index of triangle t among the candidates, or -1
inline int find(const std::int32_t* tris, int n, int t) {
  const std::int32_t* p = std::lower_bound(tris, tris + n, t);
  return (p != tris + n && *p == t) ? static_cast<int>(p - tris) : -1;
}

// true if every triangle in [first, last) is a candidate whose closest point is
// the same feature (edge or vertex id `id`), and `self` is the smallest of them
inline bool shared_feature_is_minimum(const TriMesh& mesh, const std::int32_t* tris, int n, const ClosestPoint* cps,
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

// lexicographically positive: the first non-zero component is > 0
inline bool positive(const Vec3& s) { return s.x != 0 ? s.x > 0 : (s.y != 0 ? s.y > 0 : s.z > 0); }

// false if a periodic copy of the mesh makes this edge/vertex contact at
// (body-frame) point p not a contact of its own (see the header)
inline bool seam_feature_is_minimum(const TriMesh& mesh, const Vec3& c_B, const ClosestPoint& cp, const Vec3* shifts,
                                    int nshifts) {
  thread_local std::vector<int> near;
  const double tol = 1e-9 * (norm(mesh.bounds_hi() - mesh.bounds_lo()) + std::sqrt(cp.dist2));
  for (int s = 0; s < nshifts; ++s) {
    const Vec3 q = cp.point + shifts[s];
    near.clear();
    mesh.triangles_near(q, tol, near);
    for (const int t : near) {
      const ClosestPoint o = closest_point_on_triangle(c_B + shifts[s], mesh.vertex(t, 0), mesh.vertex(t, 1), mesh.vertex(t, 2));
      if (o.feature == Feature::face) return false;       // a face across the seam is closer
      if (norm2(o.point - q) > tol * tol) return false;   // the copy's nearest point is elsewhere
      if (positive(shifts[s])) return false;              // the same seam point: the copy counts it
    }
  }
  return true;
}

// Of the accepted contacts, drops each one whose normal lies within the
// smooth angle (cos_smooth: its cosine) of a nearer accepted one's (ties: the larger triangle index
// goes), compared with the contacts as accepted before any is dropped, so that
// the result does not depend on the candidates' order; returns the count left.
// A centre on the surface (distance 0) has no normal of its own and is kept.
inline int keep_nearest_per_smooth_patch(const Vec3& c_B, const std::int32_t* tris, int n, const ClosestPoint* cps,
                                         std::uint8_t* accepted, int count, double cos_smooth) {
  constexpr std::uint8_t kDropped = 2;  // accepted before, dropped now
  for (int k = 0; k < n; ++k) {
    if (!accepted[k] || !(cps[k].dist2 > 0)) continue;
    const Vec3 nk = (1.0 / std::sqrt(cps[k].dist2)) * (c_B - cps[k].point);
    for (int q = 0; q < n; ++q) {
      if (q == k || !accepted[q] || !(cps[q].dist2 > 0)) continue;
      const bool nearer = cps[q].dist2 < cps[k].dist2 || (cps[q].dist2 == cps[k].dist2 && tris[q] < tris[k]);
      if (!nearer) continue;
      const Vec3 nq = (1.0 / std::sqrt(cps[q].dist2)) * (c_B - cps[q].point);
      if (dot(nk, nq) > cos_smooth) {
        accepted[k] = kDropped;
        --count;
        break;
      }
    }
  }
  for (int k = 0; k < n; ++k) accepted[k] = accepted[k] == kDropped ? 0 : accepted[k];
  return count;
}

}  // namespace mesh_contact_detail

// tris: candidate triangles, ascending; c_B: sphere centre in the mesh frame;
// cos_smooth: the cosine of the wall's smooth angle (> 1: every face contact counts).
// Fills cps[k] for every candidate and sets accepted[k]; returns the count accepted.
//
// Periodic domains: `shifts` are the periodic translations (mesh frame) under
// which the mesh repeats.  A mesh spanning the period (a chute floor) meets
// its copy along seams: its open border edges are interior edges of the
// periodic surface.  An edge or vertex contact is then also checked against
// the triangles of the copies that share its point: rejected if one of them
// is closer (a face beyond the seam) and, where the copy's closest point is
// the same seam feature, counted once (by the copy at the largest shift).
// Without this a sphere on the seam gets a contact from itself and one from
// its periodic image: up to twice the normal force.
// (inline: the contact kernels inline it into each instruction-set clone, dem/isa.hpp)
inline int resolve_mesh_contacts(const TriMesh& mesh, const Vec3& c_B, double radius, const std::int32_t* tris, int n,
                                 ClosestPoint* cps, std::uint8_t* accepted, double cos_smooth, const Vec3* shifts = nullptr,
                                 int nshifts = 0) {
  using namespace mesh_contact_detail;
  const double r2 = radius * radius;
  // a candidate whose plane is farther than the radius cannot touch, and then
  // shares no touched edge or vertex either (a triangle is at least as close
  // as each of its edges): skip its closest point (the margin keeps the
  // result identical to computing it)
  const double far2 = r2 * (1 + 1e-9);
  for (int k = 0; k < n; ++k) {
    const int t = tris[k];
    const double h = mesh.plane_distance(t, c_B);
    if (h * h >= far2) {
      cps[k] = {{}, INFINITY, Feature::face, 0};
      continue;
    }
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
    if (ok && nshifts > 0 && cp.feature != Feature::face) ok = seam_feature_is_minimum(mesh, c_B, cp, shifts, nshifts);
    if (ok) {
      accepted[k] = 1;
      ++count;
    }
  }
  if (count > 1 && cos_smooth <= 1) count = keep_nearest_per_smooth_patch(c_B, tris, n, cps, accepted, count, cos_smooth);
  return count;
}


}  // namespace augur::dem
