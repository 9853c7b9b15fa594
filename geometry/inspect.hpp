// Mesh inspection: what a user must confirm before a run.
//
// Checks (open and non-manifold edges, inconsistent or inward normals,
// degenerate and duplicate triangles, triangle size against the particles,
// connected bodies), the rotation axis found from the geometry and, for a
// screw, its outer and shaft diameters, pitch, length, number of starts and
// hand.  The method is in docs/geometry.md.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "dem/trimesh.hpp"
#include "dem/vec3.hpp"
#include "geometry/screw.hpp"

namespace augur::geometry {

struct Axis {
  Vec3 point_m;         // a point on the axis (the end of the mesh with the lowest axial coordinate)
  Vec3 direction{0, 0, 1};
};

struct InspectOptions {
  double particle_diameter_m = 0;  // > 0: triangle sizes and mesh size are judged against it
  std::optional<Axis> axis;        // given: used instead of the detected axis
  bool find_axis = true;           // false: checks only (a fixed housing)
};

struct AxisReport {
  bool found = false;
  bool given = false;            // taken from the options, not detected
  Axis axis;
  double fit_rms_rel = 0;        // RMS distance of the outer vertices from the fitted cylinder / its radius
  double envelope_ratio = 0;     // min / max over 72 sectors of the outermost radius (1 = round)
  std::string why_not;           // when not found
};

struct ScrewReport {
  bool is_screw = false;         // helical flight faces were found
  double outer_diameter_m = 0;
  double shaft_diameter_m = 0;   // 0: no cylindrical shaft found
  double pitch_m = 0;            // axial advance of one flight per turn (median)
  double pitch_min_m = 0, pitch_max_m = 0;  // over ten axial slices
  bool variable_pitch = false;
  double length_m = 0;           // axial extent of the mesh
  double flight_thickness_m = 0; // axial, measured halfway between shaft and flight tip
  int starts = 0;
  Hand hand = Hand::right;
  std::string why_not;
};

struct MeshReport {
  std::string source;            // file name or "generated"
  std::size_t triangles = 0, vertices = 0;
  Vec3 lo_m, hi_m;
  double edge_min_m = 0, edge_mean_m = 0, edge_max_m = 0;
  int open_edges = 0;            // edges used by one triangle
  int nonmanifold_edges = 0;     // edges used by more than two
  int inconsistent_normals = 0;  // neighbours wound the same way round a shared edge
  bool inward_normals = false;   // closed and the enclosed volume is negative
  int degenerate = 0, duplicate = 0;
  int bodies = 0;                // connected pieces (sharing vertices)
  double volume_m3 = 0;          // enclosed volume (closed meshes)
  double particle_diameter_m = 0;
  int small_triangles = 0;       // longest edge < particle diameter / 10
  int large_triangles = 0;       // longest edge > 10 particle diameters
  bool size_mismatch = false;    // mesh far too small or large for the particles
  bool unusable = false;         // non-finite or out-of-range data, no triangles: warnings[0] says which
  AxisReport axis;
  ScrewReport screw;
  std::vector<std::string> warnings;  // one line each, with the fix
};

MeshReport inspect(const dem::TriMesh& mesh, const InspectOptions& opt = {});

// A mesh far larger than the simulation domain (its largest extent over
// kMaxMeshToDomain times the domain's): a wrong unit scale (a 20 mm part read
// in metres, inches taken for millimetres), never a wall the particles can
// use.  The reason, with both sizes, or nothing.
constexpr double kMaxMeshToDomain = 10;
std::optional<std::string> mesh_domain_mismatch(const dem::TriMesh& mesh, const Vec3& domain_lo_m, const Vec3& domain_hi_m);
std::string report_text(const MeshReport& r);
std::string report_json(const MeshReport& r);

}  // namespace augur::geometry
