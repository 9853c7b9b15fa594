// Two-body checks of a contact law in Augur and in LIGGGHTS, run by every
// benchmark against LIGGGHTS before its comparison is trusted
// (shared/reference/peers.md): one or two spheres of a case's material, no
// gravity, optionally against a flat two-triangle mesh of the wall material;
// the velocities and spins after a fixed number of steps.
#pragma once

#include <string>
#include <vector>

#include "dem/model.hpp"
#include "dem/vec3.hpp"

namespace augur::bench {

// What the checks need of a case: its model (materials, contact law, step;
// the walls, domain and gravity are replaced), the particles' and the mesh's
// material and, for LIGGGHTS, the same material as input lines.
struct TwoBodyMaterial {
  dem::Model model;
  int particle_material = 0, wall_material = 0;
  double diameter_m = 0;
  // LIGGGHTS: atom types of the particle and the mesh (1-based), their count,
  // the `fix property/global` lines and the granular model ("model hertz tangential history ...")
  int particle_type = 1, wall_type = 1, types = 1;
  std::string liggghts_properties;
  std::string liggghts_model;
};

struct TwoBody {
  // the figure printed: the restitution of a head-on impact, the rebound v_x and
  // omega_y of an oblique one, v_x of a sphere rolling on the mesh
  enum class Figure { restitution, rebound, rolling_speed };
  std::string name;
  std::vector<Vec3> x, v, w;  // initial positions, velocities, spins (w empty: at rest)
  bool mesh = false;
  long steps = 400;
  Figure figure = Figure::restitution;
  Vec3 gravity;               // none unless given (rolling)
};

// The standard set: pair head-on 1 m/s and at 45 deg (relative (1, 0, 1) m/s), sphere on the mesh
// head-on 1 m/s and at 45 deg (1, 0, -1) m/s.
std::vector<TwoBody> standard_two_body_cases(double diameter_m);

struct TwoBodyOut {
  std::vector<Vec3> v, w;  // sorted by height
  bool ok = false;
};

TwoBodyOut two_body_augur(const TwoBodyMaterial& m, const TwoBody& tb);
// keep_dir: keep LIGGGHTS's files there (empty: a temporary folder)
TwoBodyOut two_body_liggghts(const TwoBodyMaterial& m, const TwoBody& tb, const std::string& liggghts,
                             const std::string& keep_dir);
// the figure of a check as printed in the benchmark tables
std::string two_body_figure(const TwoBody& tb, const TwoBodyOut& o);

}  // namespace augur::bench
