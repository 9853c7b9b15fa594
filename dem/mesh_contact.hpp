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
int resolve_mesh_contacts(const TriMesh& mesh, const Vec3& c_B, double radius, const std::int32_t* tris, int n,
                          ClosestPoint* cps, std::uint8_t* accepted);

}  // namespace augur::dem
