// What a contact law reads and writes for one contact.
//
// Conventions (used by every piece): the contact is between particle i and
// another body (particle j or a wall).  n points from the other body towards
// i, so a repulsive force on i is along +n.  Relative velocities are those of
// i's material point at the contact minus the other body's.
#pragma once

#include "dem/vec3.hpp"

namespace augur::dem {

struct ContactKinematics {
  Vec3 n;             // unit normal, other body -> i
  double delta = 0;   // overlap (m), > 0 in contact
  double inv_delta = 0;  // 1 / delta (1/m)
  Vec3 v_rel;         // contact-point velocity of i minus the other body's (m/s)
  Vec3 w_rel;         // omega_i - omega_other (rad/s)
  double m_eff = 0;   // effective mass m* = m_i m_j / (m_i + m_j), or m_i against a wall (kg)
  double inv_m_eff = 0;  // 1 / m* (1/kg)
  double r_eff = 0;   // effective radius R* = R_i R_j / (R_i + R_j), or R_i against a wall (m)
  double i_eff = 0;   // effective rotational inertia about the contact point (kg m^2), EPSD only
  double inv_r_sum = 0;  // 1 / (R_i + R_j), 0 against a wall (1/m); pieces with kNeedsRadiusSum only
  // the rolling laws with a static branch or each particle's own spin (rolling.hpp kNeedsSpin) only:
  Vec3 w_i, w_j;                 // angular velocities of i and of the other body (rad/s)
  double arm_i = 0, arm_j = 0;   // centre-to-contact distances (m); arm_j = 0 against a wall
  double inv_inertia_i = 0, inv_inertia_j = 0;  // 1 / I (1/(kg m^2)); 0 for a wall
};

// Per-contact memory the engine stores between steps (one slot per contact).
struct ContactHistory {
  Vec3* xi = nullptr;      // tangential spring displacement (m), in the current tangent plane
  Vec3* m_roll = nullptr;  // rolling history (N m), Rolling::kHistorySlots moments: EPSD's spring, the held moments
  double* cohesion = nullptr;  // the cohesion piece's (its kHistorySize doubles), or none
};

struct ContactForce {
  Vec3 force;    // total force on i (N)
  Vec3 f_t;      // its tangential part (N), for the torque r x F_t
  Vec3 m_roll;   // rolling-resistance moment on i (N m)
  Vec3 m_roll_j; // ... on the other body (N m): -m_roll but for edem_standard between particles
  double f_n = 0;  // normal force magnitude, >= 0 or negative in tension (N)
  // energy dissipated over the step (J): normal dashpot, tangential, rolling (dem/model.hpp EnergyLedger),
  // d_n and d_t at the drift's velocity; the tally kernels add the step's velocity change
  // through the dissipative forces below, once every particle's forces are summed (dem/forces.hpp)
  double d_n = 0, d_t = 0, d_r = 0;
  double f_dn = 0;  // the normal dashpot's force on i, along n (N)
  Vec3 f_dt;        // the tangential force's dissipative part on i: all of it sliding, the dashpot sticking (N)
  Vec3 m_d, m_d_j;  // the rolling moments' dissipative parts on i and on the other body (N m; RollingOut)
};

// Rotates a history vector into the tangent plane of n, keeping its magnitude
// (as LAMMPS granular and LIGGGHTS do): the contact frame turns with the pair.
//   h <- (h - (h.n) n) |h| / |h - (h.n) n|
// The rescale factor is 1/sqrt(1 - eps), eps = (h.n)^2/|h|^2.  The contact
// normal turns little in one step (eps ~ 1e-9), so the series
// 1 + eps/2 + 3 eps^2/8 is used for eps < 1e-6, where the dropped terms
// (< 5/16 eps^3) are below the rounding of a double.  Written without
// branches (both candidates computed, one selected) so that the force loop
// vectorises; h = 0 stays 0.
inline void rotate_into_tangent_plane(Vec3& h, const Vec3& n) {
  const double h2 = norm2(h);
  const double hn = dot(h, n);
  const Vec3 p = h - hn * n;
  const double p2 = norm2(p);
  const double eps = hn * hn / (h2 > 0.0 ? h2 : 1.0);
  const double exact = p2 > 0.0 ? std::sqrt(h2 / (p2 > 0.0 ? p2 : 1.0)) : 1.0;
  const double s = eps < 1e-6 ? 1.0 + eps * (0.5 + 0.375 * eps) : exact;
  h = s * p;
}

}  // namespace augur::dem
