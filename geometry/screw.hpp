// Parametric screws and housings as closed triangle meshes.
//
// A screw is built in its own frame (axis = +z from z = 0 to z = L), then
// placed with its axis point and direction.  Every surface is generated from
// shared vertex rows, so the result is one watertight, consistently oriented
// (outward) surface: shaft lateral face with the flight roots cut out, flight
// faces meeting the shaft exactly along helices, radial end faces of each
// flight, and end caps.  docs/geometry.md has the conventions.
#pragma once

#include <map>
#include <string>
#include <vector>

#include "dem/trimesh.hpp"
#include "dem/vec3.hpp"

namespace augur::geometry {

enum class Hand { right, left };

// one knot of a pitch schedule: the pitch at an axial position (linear in between)
struct PitchKnot {
  double z_m = 0;      // distance from the inlet end along the axis
  double pitch_m = 0;  // axial advance of one flight per turn
};

struct ScrewParams {
  double outer_diameter_m = 0.1;
  double shaft_diameter_m = 0.04;
  double pitch_m = 0.1;                  // constant pitch, used when pitch_schedule is empty
  std::vector<PitchKnot> pitch_schedule; // variable pitch: knots, ascending z (>= 1 knot)
  double flight_thickness_m = 0.005;     // axial thickness of the flight
  double length_m = 0.5;                 // shaft length (the flights lie inside it)
  int starts = 1;                        // 1, 2 or 3 flights, evenly spaced
  Hand hand = Hand::right;
  Vec3 axis_point_m{0, 0, 0};            // inlet end of the shaft, on the axis
  Vec3 axis{0, 0, 1};                    // towards the outlet end
  double flight_cutout_m = 0;            // flight-free shaft length at the outlet end
  double flight_margin_m = -1;           // flight-free length at the inlet end (< 0: half the thickness)
  double target_edge_m = 0;              // triangle edge length (<= 0: outer diameter / 32)

  double pitch_at(double z_m) const;     // pitch at axial position z
};

// Throws std::invalid_argument naming the parameter and the expected range.
void validate(const ScrewParams& p);
dem::TriMesh make_screw(const ScrewParams& p);

struct HousingParams {
  enum class Shape { tube, trough };     // trough: U (half-round bottom, vertical sides, flat cover)
  Shape shape = Shape::trough;
  double screw_outer_diameter_m = 0.1;
  double clearance_m = 0.005;            // radial clearance between flight and inner wall
  double length_m = 0.5;                 // inner length between the end plates
  double wall_thickness_m = 0.003;
  double trough_height_m = -1;           // trough: axis to inner cover (< 0: inner radius)
  // inlet: opening in the top at the inlet end; outlet: opening in the bottom at the far end
  double inlet_start_m = -1;             // axial start of the inlet (< 0: a quarter screw diameter)
  double inlet_length_m = -1;            // (< 0: one screw diameter)
  double inlet_width_m = -1;             // across the axis (< 0: 0.7 of the inner width)
  double outlet_length_m = -1;           // ends a quarter diameter before the far plate (< 0: one screw diameter)
  double outlet_width_m = -1;            // (< 0: 0.7 of the inner width)
  double hopper_height_m = 0;            // > 0: rectangular hopper above the inlet (trough only)
  Vec3 axis_point_m{0, 0, 0};            // where the screw's inlet end is
  Vec3 axis{0, 0, 1};
  Vec3 up{0, 1, 0};                      // direction of the cover / inlet (made normal to the axis)
  double target_edge_m = 0;              // (<= 0: screw outer diameter / 32)
};

void validate(const HousingParams& p);
// A housing round a screw: same axis, the screw's outer diameter, `clearance_m` radially
// and at both end plates; other members keep their defaults.
HousingParams housing_around(const ScrewParams& screw, double clearance_m);
dem::TriMesh make_housing(const HousingParams& p);

// Reads parameters from a key -> value map (scenario loader, CLI): keys are the
// member names above, e.g.
// outer_diameter_m, pitch_m, pitch_schedule ("z:p,z:p"), starts, hand (right|left),
// axis_point_m ("x,y,z"), axis ("x,y,z").  Throws std::invalid_argument naming the key.
ScrewParams screw_params_from_map(const std::map<std::string, std::string>& kv);
HousingParams housing_params_from_map(const std::map<std::string, std::string>& kv);

}  // namespace augur::geometry
