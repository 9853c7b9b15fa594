// Rolling resistance.  The codes define it differently (docs/validation/
// rolling_friction.md has the table of which Augur law and mu_r reproduce
// each code's):
//   cdt            Ai, Chen, Rotter & Ooi, "Assessment of rolling resistance models in
//                  discrete element simulations", Powder Technology 206 (2011) 269-282,
//                  model A; LIGGGHTS `rolling_friction cdt`: the relative rotation, arm R*
//   epsd           the same paper's model C (EDEM "type C", LIGGGHTS `epsd`)
//   edem_standard  EDEM's default "standard rolling friction": each particle's own
//                  angular velocity, arm R_i (its centre-to-contact distance)
//   edem_rvd       EDEM's "RVD" (relative velocity dependent): the relative rotation, arm R*,
//                  against geometry the particle's own angular velocity
// omega_r is the relative angular velocity omega_i - omega_j (omega_j: the
// other particle's, or the wall's) projected on the tangent plane.
// Each law returns the moments on i and on the other body and the energy it
// dissipated over the step; whether a wall feels its moment is the kernel's
// choice (ContactModelSpec::rolling_torque_on_walls).  Every law but none
// needs tangential friction (registry.cpp: rolling on frictionless spheres
// is not composed).
#pragma once

#include <cmath>

#include "dem/contact/contact.hpp"
#include "dem/material.hpp"

namespace augur::dem {

struct RollingOut {
  Vec3 m_i, m_j;  // moments on i and on the other body (N m)
  double d = 0;   // dissipated over the step (J), at the drift's rotation (the kernels add the rest, forces.hpp)
  Vec3 md_i, md_j;  // their dissipative parts: all of them, but EPSD's spring while it holds
};

struct NoRolling {
  static constexpr const char* kName = "none";
  static constexpr int kHistorySlots = 0;  // history moments per contact (0: no history)
  static constexpr bool kNeedsSpin = false;
  static RollingOut moment(const PairCoeffs&, const ContactKinematics&, const Vec3&, double, double, double, Vec3*) {
    return {};
  }
  static double energy(const PairCoeffs&, double, double, const Vec3*) { return 0.0; }
};

namespace rolling_detail {

inline Vec3 tangential_part(const Vec3& w, const Vec3& n) { return w - dot(w, n) * n; }

// A constant torque of magnitude M against the rotation w, with a static
// branch: a torque that would reverse w within a step stops it instead, and
// what holds a contact at rest is remembered.
//   wdot_f  the rate of change of w this contact's friction force gives alone (rad/s^2)
//   mob     dw/dt per N m of this torque (1/(kg m^2))
//   T_h     the contact's held moment (history), T_h <- T_h - k_h w dt,
//           k_h = kHoldStiffness E* R*^3 (a stiff rolling spring)
// Static (what holds w at rest, if within M):
//   T_s = T_h - (wdot_f + g w / dt) / mob,   |T_s| <= M
// The rate term cancels the contact's own friction torque and takes the
// fraction g of w off per step (g = 1/8 keeps the sum over a particle's
// contacts below the stability bound 2 for up to 16 contacts).  It alone holds
// a sphere on an incline, whose friction is its only torque; in a packing a
// sphere is turned by its other contacts' friction too, which a rate holds
// only at a creep w ~ (their torque) mob dt / g (the heap of
// scenarios/lab/repose_heap.yaml crept at mm/s and stood 5 deg below EPSD's).
// T_h integrates that creep into a moment that balances those torques.
// Beyond M the dynamic branch T = -M w/|w| (w = 0: along T_s), and
// T_h = T + wdot_f / mob capped at M: what with the friction-cancelling part
// gives T, so a rotation that stops is held at once, and whose energy vanishes
// with the load as the contact ends.  k_h's deflection at the cap,
// M / k_h ~ 13 mu_r (delta/R*)^1.5 rad, is a few mrad; its oscillation with the
// sphere's inertia is omega dt < 0.3 per contact at a Rayleigh fraction 0.2.
// Energy: |T_h|^2 / (2 k_h) is stored (hold_energy); dissipated, -(T - T_h).w dt
// while static, -T.w dt less the stored energy's change at the cap.
inline constexpr double kStaticGain = 0.125;
inline constexpr double kHoldStiffness = 0.1;  // k_h / (E* R*^3)

inline double hold_stiffness(const PairCoeffs& c, double r_eff) { return kHoldStiffness * c.E_star * r_eff * r_eff * r_eff; }
inline double hold_energy(const PairCoeffs& c, double r_eff, const Vec3* t_h) {
  const double k = hold_stiffness(c, r_eff);
  return k > 0.0 ? 0.5 * norm2(*t_h) / k : 0.0;
}

struct Limited {
  Vec3 t;      // the moment
  double d;    // dissipated over the step (J), at w
  Vec3 t_d;    // its dissipative part
};

inline Limited limited_torque(const Vec3& w, const Vec3& wdot_f, double mob, double M, double dt, double k_h, Vec3& t_h) {
  const double inv_mob = mob > 0.0 ? 1.0 / mob : 0.0;
  const double u_old = k_h > 0.0 ? 0.5 * norm2(t_h) / k_h : 0.0;
  t_h -= (k_h * dt) * w;
  const Vec3 own = -inv_mob * wdot_f;  // cancels this contact's friction torque
  const Vec3 rate = own - (inv_mob * (dt > 0.0 ? kStaticGain / (dt > 0.0 ? dt : 1.0) : 0.0)) * w;  // dt = 0: forces without a step
  const Vec3 held = t_h + rate;
  const double h2 = norm2(held), w2 = norm2(w);
  if (h2 <= M * M) return {held, -dot(rate, w) * dt, rate};
  const Vec3 dir = w2 > 0.0 ? (-1.0 / std::sqrt(w2)) * w : (1.0 / std::sqrt(h2)) * held;
  const Vec3 t = M * dir;
  // the held moment that with the friction-cancelling part gives t (t_h = t would count that part
  // twice and keep the contact at its cap, chattering about rest as plain model A; the g w / dt
  // part is damping, not held), capped at M so that it vanishes with the load
  const Vec3 rest = t - own;
  const double r2 = norm2(rest);
  const Vec3 capped = r2 > M * M ? (M / std::sqrt(r2)) * rest : rest;
  t_h = k_h > 0.0 ? capped : Vec3{};  // (k_h = 0: no held moment, the static branch's rate term alone)
  const double u_new = k_h > 0.0 ? 0.5 * norm2(t_h) / k_h : 0.0;
  return {t, -dot(t, w) * dt - (u_new - u_old), t};
}

// the relative form (cdt, edem_rvd): T on i, -T on the other body, against the
// tangential part of w (omega_i - omega_j, or against a wall the chosen rotation)
inline RollingOut relative(const PairCoeffs& c, const ContactKinematics& k, const Vec3& w_full, const Vec3& f_t,
                           double f_load, double dt, Vec3* t_h) {
  const Vec3 w = tangential_part(w_full, k.n);
  const Vec3 fxn = cross(f_t, k.n);  // friction's torque per arm, on i and on j alike
  const Vec3 wdot_f = (k.arm_i * k.inv_inertia_i - k.arm_j * k.inv_inertia_j) * fxn;
  const double mob = k.inv_inertia_i + k.inv_inertia_j;
  const double M = c.mu_roll * k.r_eff * (f_load > 0.0 ? f_load : 0.0);
  rotate_into_tangent_plane(*t_h, k.n);
  const Limited l = limited_torque(w, wdot_f, mob, M, dt, hold_stiffness(c, k.r_eff), *t_h);
  return {l.t, -1.0 * l.t, l.d, l.t_d, -1.0 * l.t_d};
}

}  // namespace rolling_detail

// Model A, constant directional torque (CDT), Ai et al. (2011), LIGGGHTS cdt:
//   M_r = -mu_r R* F_n omega_r / |omega_r|       on i; -M_r on the other body
// with the static branch of rolling_detail::limited_torque.  A sphere rolling
// on a flat wall decelerates at (5/7) mu_r g; on an incline it holds for
// tan(theta) < mu_r and rolls at (5/7) g (sin(theta) - mu_r cos(theta)) above.
// Dissipated over the step: -M_r.omega_r dt at the drift's omega_r (with the kernels' second half).
struct CdtRolling {
  static constexpr const char* kName = "cdt";
  static constexpr int kHistorySlots = 1;  // the held moment
  static constexpr bool kNeedsSpin = true;
  static RollingOut moment(const PairCoeffs& c, const ContactKinematics& k, const Vec3& f_t, double f_load, double,
                           double dt, Vec3* t_h) {
    return rolling_detail::relative(c, k, k.w_rel, f_t, f_load, dt, t_h);
  }
  static double energy(const PairCoeffs& c, double, double r_eff, const Vec3* t_h) {
    return rolling_detail::hold_energy(c, r_eff, t_h);
  }
};

// EDEM's RVD rolling friction (Altair EDEM help, "RVD Rolling Friction Model"):
// model A with the relative rotation of two particles and R*; against
// geometry the particle's own omega_i (EDEM: v_t = R_i omega_i x n), so a
// particle riding a turning drum is braked against its absolute spin.
// (EDEM's help prints tau_j = tau_i; Augur applies the reaction -tau_i.)
// Static branch as cdt.
struct EdemRvdRolling {
  static constexpr const char* kName = "edem_rvd";
  static constexpr int kHistorySlots = 1;  // the held moment
  static constexpr bool kNeedsSpin = true;
  static RollingOut moment(const PairCoeffs& c, const ContactKinematics& k, const Vec3& f_t, double f_load, double,
                           double dt, Vec3* t_h) {
    const bool wall = k.arm_j == 0.0;
    const Vec3 w{wall ? k.w_i.x : k.w_rel.x, wall ? k.w_i.y : k.w_rel.y, wall ? k.w_i.z : k.w_rel.z};
    RollingOut out = rolling_detail::relative(c, k, w, f_t, f_load, dt, t_h);
    // against a wall the moment acts on omega_i, its reaction on the wall's rotation w_j: the
    // loss is -M.(omega_i' - w_j) dt, relative() counted -M.omega_i' dt
    if (wall) out.d += dot(out.m_i, k.w_j) * dt;
    return out;
  }
  static double energy(const PairCoeffs& c, double, double r_eff, const Vec3* t_h) {
    return rolling_detail::hold_energy(c, r_eff, t_h);
  }
};

// EDEM's standard rolling friction (Altair EDEM help, "Standard Rolling Friction Model"):
//   tau_i = -mu_r F_n R_i omega_i / |omega_i|,  tau_j = -mu_r F_n R_j omega_j / |omega_j|
// each particle braked against its own angular velocity (the whole vector,
// spin about the normal too), R_i its centre-to-contact distance; the two
// torques are independent (no reaction: angular momentum is not conserved,
// as in EDEM).  Against a wall, the wall's reaction is -tau_i.  Twice the cdt
// torque for equal spheres rolling on each other (R_i = 2 R*), and a torque on
// two spheres turning together, where the relative laws give none.  Static
// branch per particle as cdt, each particle with its own held moment (two per
// contact between particles, one against a wall: its rotation is the wall's).
// Dissipated: -(tau_i.omega_i + tau_j.omega_j) dt less the held moments' stored energy's change.
struct EdemStandardRolling {
  static constexpr const char* kName = "edem_standard";
  static constexpr int kHistorySlots = 2;  // the held moments: t_h[0] i's, t_h[1] j's (a wall's stays 0)
  static constexpr bool kNeedsSpin = true;
  static RollingOut moment(const PairCoeffs& c, const ContactKinematics& k, const Vec3& f_t, double f_load, double,
                           double dt, Vec3* t_h) {
    using rolling_detail::limited_torque;
    const double load = c.mu_roll * (f_load > 0.0 ? f_load : 0.0);
    const double k_h = rolling_detail::hold_stiffness(c, k.r_eff);
    const Vec3 fxn = cross(f_t, k.n);
    const bool wall = k.arm_j == 0.0;
    const rolling_detail::Limited li =
        limited_torque(k.w_i, (k.arm_i * k.inv_inertia_i) * fxn, k.inv_inertia_i, load * k.arm_i, dt, k_h, t_h[0]);
    if (wall) return {li.t, -1.0 * li.t, li.d - dot(-1.0 * li.t, k.w_j) * dt, li.t_d, -1.0 * li.t_d};
    const rolling_detail::Limited lj =
        limited_torque(k.w_j, (k.arm_j * k.inv_inertia_j) * fxn, k.inv_inertia_j, load * k.arm_j, dt, k_h, t_h[1]);
    return {li.t, lj.t, li.d + lj.d, li.t_d, lj.t_d};
  }
  static double energy(const PairCoeffs& c, double, double r_eff, const Vec3* t_h) {
    return rolling_detail::hold_energy(c, r_eff, &t_h[0]) + rolling_detail::hold_energy(c, r_eff, &t_h[1]);
  }
};

// Model C, elastic-plastic spring-dashpot (EPSD):
//   k_r  = 2.25 S_n mu_r^2 R*^2                       rolling stiffness (S_n: normal tangent stiffness)
//   M_k <- rotate(M_k) - k_r omega_r dt,  |M_k| <= M_m = mu_r R* F_n   spring, capped (plastic)
//   M_d  = -eta_r 2 sqrt(I_r k_r) omega_r             dashpot, off once the spring is at M_m
//   M_r  = M_k + M_d                                  on i; -M_r on the other body
// I_r = [1/(I_i + m_i r_i^2) + 1/(I_j + m_j r_j^2)]^-1 (Ai et al. eq. 14).
// A sphere on an incline stays at rest for tan(theta) < mu_r and rolls above.
// Dissipated over the step (as for the tangential spring, U_r = |M_k|^2 / (2 k_r)):
//   elastic   c_r |omega_r|^2 dt                   the dashpot (the spring's update loses nothing:
//                                                  the half kicks apply the moments before and after
//                                                  it, (M_k + M_k')/2 . omega_r dt = -(U_r' - U_r))
//   plastic   -M_r.omega_r dt - (U_r' - U_r)       work in not kept by the capped spring
//   both      |M_k|^2 / 2 (1/k_r,old - 1/k_r)      the spring's energy lost as k_r follows S_n at a
//                                                  fixed moment (stiffness_drop, the step before's k_r)
struct EpsdRolling {
  static constexpr const char* kName = "epsd";
  static constexpr int kHistorySlots = 1;  // the spring moment
  static constexpr bool kNeedsSpin = false;
  static RollingOut moment(const PairCoeffs& c, const ContactKinematics& k, const Vec3&, double f_n, double s_n,
                           double dt, Vec3* m_k) {
    Vec3& mk = *m_k;
    rotate_into_tangent_plane(mk, k.n);
    const double mk2_old = norm2(mk);
    const Vec3 w = k.w_rel - dot(k.w_rel, k.n) * k.n;
    const double kr = 2.25 * s_n * c.mu_roll * c.mu_roll * k.r_eff * k.r_eff;
    mk -= (kr * dt) * w;
    const double m_max = c.mu_roll * k.r_eff * (f_n > 0.0 ? f_n : 0.0);
    const double mk2 = norm2(mk);
    if (mk2 >= m_max * m_max) {  // fully mobilised: plastic, no dashpot
      if (mk2 > 0.0) mk *= m_max / std::sqrt(mk2);
      const double d = -dot(mk, w) * dt - (kr > 0.0 ? 0.5 * (norm2(mk) - mk2_old) / kr : 0.0);
      return {mk, -1.0 * mk, d, mk, -1.0 * mk};
    }
    const double cr = c.rolling_damping * 2.0 * std::sqrt(k.i_eff * kr);
    const Vec3 m = mk - cr * w;
    const Vec3 md = -cr * w;
    return {m, -1.0 * m, cr * norm2(w) * dt, md, -1.0 * md};
  }
  static double energy(const PairCoeffs& c, double s_n, double r_eff, const Vec3* m_k) {
    const double kr = 2.25 * s_n * c.mu_roll * c.mu_roll * r_eff * r_eff;
    return kr > 0.0 ? 0.5 * norm2(*m_k) / kr : 0.0;
  }
  // U_r(k_r,old) - U_r(k_r) at the moment before this step's update (the rotation keeps |M_k|);
  // none for a new contact (no stiffness before)
  static double stiffness_drop(const PairCoeffs& c, double r_eff, double s_n_old, double s_n, const Vec3* m_k) {
    return s_n_old > 0.0 ? energy(c, s_n_old, r_eff, m_k) - energy(c, s_n, r_eff, m_k) : 0.0;
  }
};

}  // namespace augur::dem
