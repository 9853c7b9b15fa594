// The moving-mesh benchmark case, defined once: a parametric screw (the
// conveyor scenario's, D = 60 mm, pitch 60 mm) turning at a prescribed speed
// in a closed box, half buried in a settled bed of spheres.  Augur builds it
// from screw_model(); the LIGGGHTS input (fix mesh/surface/stress + fix
// move/mesh rotate + fix wall/gran) is generated from the same numbers by
// write_liggghts_case(), from the very same settled positions.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dem/model.hpp"
#include "dem/vec3.hpp"
#include "geometry/screw.hpp"

namespace augur::bench {

struct ScrewCase {
  std::int64_t count = 4000;             // particles
  double diameter_m = 5e-3;              // monodisperse
  double density_kg_m3 = 1000;
  double youngs_modulus_Pa = 5e6;        // particles and walls
  double poisson_ratio = 0.3;
  double restitution = 0.5;              // effective normal restitution (EDEM Hertz-Mindlin damping)
  double friction = 0.5;                 // particle-particle and particle-wall
  double dt_s = 2e-5;                    // 0.1 of the Rayleigh time (1.9e-4 s)
  double skin_m = 1e-3;                  // 0.4 R
  double rpm = 60;                       // screw speed; turns about -x, conveying towards +x
  std::int64_t settle_steps = 10000;     // 0.2 s with the screw at rest (untimed, Augur only)
  std::int64_t steps = 12500;            // 0.25 s turning (timed, both codes)
  std::int64_t window_steps = 6250;      // torque averaged over the last window_steps
  int torque_blocks = 10;                // the window in blocks: their means give the torque's standard error
  // screw: the conveyor scenario's (scenarios/screw_conveyor.yaml)
  double outer_diameter_m = 0.06, shaft_diameter_m = 0.024, pitch_m = 0.06, flight_thickness_m = 0.004;
  double screw_length_m = 0.234, screw_start_x_m = 0.003, target_edge_m = 0.004;
  // closed box round it: x in [0, length], y in [-half_width, half_width], z in [z_lo, z_hi]
  double box_length_m = 0.24, box_half_width_m = 0.034, box_z_lo_m = -0.034, box_z_hi_m = 0.06;
  double lattice_jitter_m = 0.25e-3;
  std::uint64_t seed = 20261213;
  bool energy_tally = false;             // tally the contact dissipation (Model::energy_tally)
  // Augur's Coulomb limit (total: LIGGGHTS's xmu |Fn|), in the settle phase too: the bed both
  // codes start from is the one Augur settles with it (elastic: main's bench before issue 10 item 3)
  dem::CoulombLimit coulomb_limit = dem::CoulombLimit::total;

  // steps per block of the torque window: window_steps / torque_blocks; the blocks end at
  // multiples of it (as LIGGGHTS's fix ave/time writes them), and the window's are those
  // wholly in the last window_steps (torque_blocks of them, or one fewer when
  // window_steps is no multiple of torque_blocks)
  std::int64_t block_steps() const;
  double omega_rad_s() const;            // rotation speed about rotation_axis()
  Vec3 rotation_axis() const { return {-1, 0, 0}; }
  double particle_mass_kg() const;
};

geometry::ScrewParams screw_params(const ScrewCase& c);
// the model: one material, six plane walls, the screw mesh; `turning` false
// keeps the screw at rest (the settle phase), true turns it from t = 0
dem::Model screw_model(const ScrewCase& c, bool turning);
// the settle phase's fill: a jittered lattice over the box, clear of the screw
dem::Fill screw_fill(const ScrewCase& c);

// The initial state both codes start the timed phase from.
struct ScrewStart {
  std::vector<Vec3> x, v, w;
};

// Writes in.screw, data.screw and screw.stl into dir (LIGGGHTS 3.8, units si).
// The input prints "AUGUR_XCM <x>" before and after the run (the centre of
// mass along the axis) and writes torque.txt: the torque of the particles on
// the screw about the origin (a point on its axis), averaged over each block
// of block_steps().  Throws std::runtime_error if a file cannot be written.
void write_liggghts_case(const ScrewCase& c, const ScrewStart& s, const std::string& dir);

}  // namespace augur::bench
