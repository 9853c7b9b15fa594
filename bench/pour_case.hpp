// The pour benchmark case, defined once: a 1 dm^3 measuring cylinder filled by
// pouring, as LAMMPS's `fix pour` pours.  Batches of spheres appear in a
// cylindrical pour region above the cylinder every time a particle takes to
// fall through the region, at random non-overlapping places, each falling at
// the speed it would have reached from the region's top; the mass rate sets
// the batch size.  Every particle, its place, velocity and insertion step is
// drawn here, so both codes of `augur bench pour` (bench/pour.cpp) and the
// tests get the very same pour.
#pragma once

#include <cstdint>
#include <vector>

#include "dem/model.hpp"
#include "dem/vec3.hpp"

namespace augur::bench {

struct PourCase {
  double diameter_m = 0.01;              // monodisperse (r = 5 mm, the perlite paper's middle size)
  double density_kg_m3 = 200;
  double youngs_modulus_Pa = 5e6;
  double poisson_ratio = 0.25;
  double restitution = 0.5;              // effective normal restitution (EDEM Hertz-Mindlin damping)
  double friction = 0.5;                 // particle-particle and particle-wall
  double rolling_friction = 0.3;         // EPSD in Augur (no rolling dashpot), sds in LAMMPS; 0: none
  // Augur's Coulomb cap; LAMMPS caps with the total normal force
  dem::CoulombLimit coulomb_limit = dem::CoulombLimit::total;
  // the measuring cylinder: radius and rim height of 1 dm^3 with H = D; its wall
  // is unbounded in height (LAMMPS's zcylinder), the strike-off at the rim
  double cylinder_radius_m = 0.0542;
  double rim_height_m = 0.1084;
  // the pour region: a cylinder of this radius, coaxial, between these heights
  double pour_radius_m = 0.035;
  double pour_lo_m = 0.25, pour_hi_m = 0.30;
  double pour_speed_m_s = 0;             // downward speed at the region's top (fix pour's vz)
  double mass_rate_kg_s = 0.1;
  std::int64_t count = 1400;             // poured in all (about 1.3 times what the cylinder holds)
  double dt_s = 2.5e-5;                  // 0.15 of the Rayleigh time
  double settle_s = 0.6;                 // after the last batch
  double skin_m = 1e-3;
  std::uint64_t seed = 20261218;

  double particle_volume_m3() const;
  double particle_mass_kg() const;
  double cylinder_volume_m3() const;
  // the rolling spring of LAMMPS's sds (N/m) equal to Augur's EPSD one, 2.25 S_n mu_r^2,
  // at the typical contact of the bed: five particle weights, Hertz against a like sphere
  double lammps_k_roll_N_m() const;
};

// one poured particle: inserted at step `step` at x with velocity v
struct PouredParticle {
  std::int64_t step = 0;
  Vec3 x, v;
};

// the whole pour, in insertion order (the particles' ids in both codes)
std::vector<PouredParticle> pour_particles(const PourCase& c);
// the last step of the run: the last batch plus settle_s
std::int64_t pour_steps(const PourCase& c, const std::vector<PouredParticle>& pour);

// the model: one material, the floor and the cylinder's wall, gravity -z, Hertz-Mindlin,
// the case's Coulomb cap (total, as LAMMPS, unless changed), EPSD rolling
dem::Model pour_model(const PourCase& c);

// What the bed is, measured the same way for every code (lab::measure_vessel, lab/measure.hpp):
//   bulk density    the mass whose centres lie below the rim over the cylinder's volume (a
//                   strike-off: a particle whose centre is above the rim is swept off)
//   by volume       the mass inside the cylinder's volume, each sphere's part below the rim
//                   (the solid in the filled space; no particle counts whole or not at all)
//   interior        the solid fraction away from the walls and the top: of a regular grid
//                   of points (1/10 d apart) within r < R - 2d and 2d < z < rim - 2d, the
//                   fraction inside a sphere
struct PourBed {
  double bulk_density_kg_m3 = 0;
  double bulk_density_by_volume_kg_m3 = 0;
  double bulk_solid_fraction = 0;
  double interior_solid_fraction = 0;
  std::int64_t below_rim = 0, in_cylinder = 0;
};
PourBed measure_pour(const PourCase& c, const std::vector<Vec3>& x);

}  // namespace augur::bench
