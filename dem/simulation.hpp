// A DEM run: model (parameters), state, workspace, and the fixed time step.
//
// One step (velocity Verlet, translation and rotation):
//   1. half kick and drift:   v += dt/2 (F/m + g),  w += dt/2 T/I,  x += dt v
//   2. walls move to t + dt (prescribed motion, or as set by a coupled model)
//   3. sinks: particles in an outlet are discharged, those leaving the domain lost
//      (those the last force evaluation found on a wall's solid side were removed after it)
//   4. sources: inlets place the particles that are due
//   5. neighbour and wall-candidate lists rebuilt if a particle moved more than
//      half the skin, a wall moved far enough, or particles came or went
//   6. contact forces at t + dt (one compiled kernel for the chosen law)
//   7. half kick:             v += dt/2 (F/m + g),  w += dt/2 T/I  (fused into the force kernel)
#pragma once

#include <cstdint>
#include <memory>
#include <stdexcept>
#include <string>

#include "dem/isa.hpp"
#include "dem/model.hpp"
#include "dem/team.hpp"

namespace augur::dem {

// Raised when an insertion cannot place what it was asked to (bad input).
class InsertionError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Energies {
  double kinetic_translational_J = 0;
  double kinetic_rotational_J = 0;
  double gravitational_J = 0;   // m g . x summed, relative to the origin: -sum m (g . x)
  double elastic_J = 0;         // stored in contact springs (normal with cohesion, tangential, rolling)
  double total() const { return kinetic_translational_J + kinetic_rotational_J + gravitational_J + elastic_J; }
};

using ForceKernel = void (*)(const Model&, State&, Workspace&, StepReport&);
using EnergyKernel = double (*)(const Model&, const State&, const Workspace&);

class Simulation {
 public:
  // Validates the model (throws std::invalid_argument with an explanation).
  Simulation(Model model, std::uint64_t seed);

  const Model& model() const { return model_; }
  const State& state() const { return state_; }
  State& mutable_state() { return state_; }
  const StepReport& report() const { return report_; }

  // threads of the step's parallel phases (dem/team.hpp); results are bitwise
  // identical for a given count, however the threads are scheduled
  void set_threads(int n);
  int threads() const { return threads_; }
  // the instruction-set path of the hot kernels, isa::active() when built (dem/isa.hpp)
  isa::Path isa_path() const { return isa_; }

  // Places a region fill now; throws InsertionError if it cannot fit.
  void fill(const Fill& spec);
  // Adds one particle (tests, scripted setups); returns its index.
  std::size_t add_particle(int material, double radius_m, const Vec3& x, const Vec3& v = {}, const Vec3& w = {});

  void step();
  void run(std::int64_t steps) {
    for (std::int64_t k = 0; k < steps; ++k) step();
  }

  // Contact forces for the current positions without moving (after setup or a checkpoint load).
  void refresh_forces();

  Energies energies() const;
  double particle_mass_kg() const;
  // Replaces the state (checkpoint restart); lists and forces are taken as saved.
  void restore(State s);
  // Hash of the whole state, as the checkpoint holds it (dem/state_visit.hpp; bitwise determinism checks).
  std::uint64_t state_hash() const;

 private:
  void validate() const;
  double mechanical_energy(std::size_t i) const;
  // returns max displacement since the last list build; `leaving` > 0 if a
  // particle is now outside the domain or inside an outlet (the sinks' scan, fused)
  double drift(int& leaving);
  void move_walls();
  void push_loaded_walls();
  void remove_sinks(int leaving);
  bool remove_crossed();
  void feed_inlets();
  Vec3 inlet_velocity(const Inlet& in, const Vec3& c, const Vec3& v) const;
  void rebuild_lists();
  double largest_radius() const;
  double wall_displacement_bound() const;
  void partition_threads();
  int chunk_count() const;
  static constexpr int kChunksPerThread = 4;
  bool place(int material, double radius, const Vec3& x, const Vec3& v);

  Model model_;
  State state_;
  Workspace ws_;
  StepReport report_;
  isa::Path isa_;
  ForceKernel forces_ = nullptr;
  EnergyKernel elastic_energy_ = nullptr;
  bool tangential_history_ = false;
  int rolling_history_ = 0;  // rolling history moments per contact (0: none)
  int cohesion_history_ = 0;  // doubles per contact
  double (*contact_reach_)(const MaterialTable&, double) = nullptr;
  int threads_ = 1;
  std::unique_ptr<Team> team_;
  std::vector<Wall::Reach> wall_reach_;
};

}  // namespace augur::dem
