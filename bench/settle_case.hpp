// The settle benchmark case, defined once: spheres released from a jittered
// lattice into a closed box settle under gravity into a bed.  The benchmark
// (bench/settle.cpp), tests and demos all build it from here; the LAMMPS
// input of the comparison is generated from the same numbers.
#pragma once

#include <cstdint>
#include <vector>

#include "dem/model.hpp"
#include "dem/vec3.hpp"

namespace augur::bench {

struct SettleCase {
  std::int64_t count = 4096;             // particles
  double diameter_m = 2e-3;              // monodisperse
  double density_kg_m3 = 250;
  double youngs_modulus_Pa = 5e6;
  double poisson_ratio = 0.3;
  double restitution = 0.5;              // effective normal restitution (EDEM Hertz-Mindlin damping)
  double friction = 0.5;                 // particle-particle and particle-wall
  double dt_s = 7.5e-6;
  std::int64_t steps = 33334;            // 0.25 s
  std::int64_t dilute_steps = 8334;      // the first phase (falling, few contacts); the rest is the dense phase
  double skin_m = 0.4e-3;
  double lattice_jitter_m = 0.24e-3;     // lattice spacing d + 2 jitter = 2.48 mm
  double velocity_jitter_m_s = 0.05;     // uniform in [-j, j] per axis
  double height_m = 0.04;                // box height (16 lattice layers fit)
  std::uint64_t seed = 20261213;
  bool energy_tally = false;           // tally the contact dissipation (Model::energy_tally)

  // lateral side of the square box: 40 mm for 4096 particles, scaled with the
  // count at constant height (the bed height is the same for every count)
  double side_m() const;
  double particle_volume_m3() const;
};

// the model: one material, six plane walls of the same material, gravity -z
dem::Model settle_model(const SettleCase& c);
// the initial jittered lattice with small random velocities
dem::Fill settle_fill(const SettleCase& c);

// Solid fraction of the settled bed, the one definition used for every code:
//   phi = N V_p / (side^2 H),  H = mean over an m x m lateral grid (cells of
//   about 2.5 d) of the highest particle top (z + r) in the cell.
double solid_fraction(const SettleCase& c, const std::vector<Vec3>& x);

}  // namespace augur::bench
