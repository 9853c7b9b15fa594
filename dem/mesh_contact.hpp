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
#pragma once

#include <cstdint>

#include "dem/trimesh.hpp"

namespace augur::dem {

// tris: candidate triangles, ascending; c_B: sphere centre in the mesh frame.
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
int resolve_mesh_contacts(const TriMesh& mesh, const Vec3& c_B, double radius, const std::int32_t* tris, int n,
                          ClosestPoint* cps, std::uint8_t* accepted, const Vec3* shifts = nullptr, int nshifts = 0);

}  // namespace augur::dem
