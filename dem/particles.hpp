// Particle state as structure-of-arrays (one array per field, LAMMPS style).
//
// Every per-particle array is listed once in `for_each_field`, so adding a
// field cannot be forgotten by permutation, deletion or checkpointing.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "dem/vec3.hpp"

namespace augur::dem {

struct Particles {
  // identity and constants of each particle
  std::vector<std::int64_t> id;      // unique, never reused (n)
  std::vector<std::int32_t> material;  // index into the material table (n)
  std::vector<double> radius;        // m (n)
  std::vector<double> mass;          // kg (n)
  std::vector<double> inv_mass;      // 1/kg (n)
  std::vector<double> inv_inertia;   // 1/(kg m^2), solid sphere I = 2/5 m R^2 (n)
  // dynamic state
  std::vector<Vec3> x;               // position, world frame (m) (n)
  std::vector<Vec3> v;               // velocity (m/s) (n)
  std::vector<Vec3> omega;           // angular velocity (rad/s) (n)
  // forces of the current step
  std::vector<Vec3> f;               // force (N) (n)
  std::vector<Vec3> torque;          // torque about the centre (N m) (n)
  // neighbour-list bookkeeping: position and slot at the last list build
  std::vector<Vec3> x_build;         // m (n)
  std::vector<std::int32_t> build_slot;  // index at the last build, -1 if inserted since (n)

  std::size_t size() const { return id.size(); }

  template <class F>
  void for_each_field(F&& fn) { each_field(*this, fn); }
  template <class F>
  void for_each_field(F&& fn) const { each_field(*this, fn); }
  // the one list, for a mutable or a const Particles
  template <class Self, class F>
  static void each_field(Self& p, F& fn) {
    fn("id", p.id);
    fn("material", p.material);
    fn("radius", p.radius);
    fn("mass", p.mass);
    fn("inv_mass", p.inv_mass);
    fn("inv_inertia", p.inv_inertia);
    fn("position", p.x);
    fn("velocity", p.v);
    fn("angular_velocity", p.omega);
    fn("force", p.f);
    fn("torque", p.torque);
    fn("x_build", p.x_build);
    fn("build_slot", p.build_slot);
  }

  // Appends one particle at rest; returns its index.
  std::size_t add(std::int64_t pid, int mat, double r, double density_kg_m3, const Vec3& pos, const Vec3& vel = {},
                  const Vec3& w = {});

  // new order: particle k of the result is old particle order[k]
  void permute(const std::vector<std::int32_t>& order);
  // drops particles whose keep[k] == 0, preserving order
  void compact(const std::vector<std::uint8_t>& keep);
};

}  // namespace augur::dem
