// Mass properties of a rigid body bounded by a closed triangle mesh (uniform density).
//
// Exact for the polyhedron: the volume integrals of 1, x_i and x_i x_j are turned into
// surface integrals by the divergence theorem and summed triangle by triangle
// (D. Eberly, "Polyhedral Mass Properties (Revisited)", Geometric Tools, 2002; the same
// integrals as B. Mirtich, J. Graphics Tools 1(2), 1996).  Coordinates are taken relative
// to the first vertex so that a mesh far from the origin loses no digits.
// The theorem needs a closed, consistently oriented surface: every directed edge (a, b)
// must meet its reverse (b, a) exactly once.  An open mesh encloses no volume; its edge
// count without a partner is reported and the integrals are not to be used.
// Moment about an axis through p along the unit d:  I = ρ ∫ |r − p|² − ((r − p)·d)² dV.
#pragma once

#include <array>
#include <vector>

#include "dem/vec3.hpp"

namespace augur::machine {

struct MeshMassProperties {
  double volume_m3 = 0;        // > 0 when the normals point outward
  Vec3 centroid_m;
  double second_moment[3][3] = {};  // ∫ (x_i − c_i)(x_j − c_j) dV about the centroid (m^5)
  int unpaired_edges = 0;      // directed edges without their reverse (0: closed and consistently wound)
  bool closed() const { return unpaired_edges == 0; }
};

MeshMassProperties mesh_mass_properties(const std::vector<Vec3>& vertices, const std::vector<std::array<int, 3>>& triangles);
// Moment of inertia (kg m^2) about the axis through point_m along axis (any length > 0).
double moment_about_axis_kg_m2(const MeshMassProperties& mp, double density_kg_m3, const Vec3& point_m, const Vec3& axis);

}  // namespace augur::machine
