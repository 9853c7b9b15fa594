// Rolling resistance, after Ai, Chen, Rotter & Ooi, "Assessment of rolling
// resistance models in discrete element simulations", Powder Technology 206
// (2011) 269-282.  omega_r is the relative angular velocity omega_i - omega_j
// projected on the tangent plane (twisting is not resisted).
#pragma once

#include <cmath>

#include "dem/contact/contact.hpp"
#include "dem/material.hpp"

namespace augur::dem {

struct NoRolling {
  static constexpr const char* kName = "none";
  static constexpr bool kHasHistory = false;
  static Vec3 moment(const PairCoeffs&, const ContactKinematics&, double, double, double, Vec3*, double& dissipated) {
    dissipated = 0;
    return {};
  }
  static double energy(const PairCoeffs&, double, double, const Vec3*) { return 0.0; }
};

// Model A, constant directional torque (CDT):
//   M_r = -mu_r R* F_n omega_r / |omega_r|
// A sphere rolling on a flat wall decelerates at (5/7) mu_r g.  The torque
// does not vanish at rest, so a resting contact chatters at the step scale
// (the known defect of model A; use EPSD for static beds).
// Dissipated over the step: -M_r.omega_r dt.
struct CdtRolling {
  static constexpr const char* kName = "cdt";
  static constexpr bool kHasHistory = false;
  static Vec3 moment(const PairCoeffs& c, const ContactKinematics& k, double f_n, double, double dt, Vec3*,
                     double& dissipated) {
    Vec3 w = k.w_rel - dot(k.w_rel, k.n) * k.n;
    const double w2 = norm2(w);
    dissipated = 0;
    if (w2 == 0.0 || f_n <= 0.0) return {};
    dissipated = c.mu_roll * k.r_eff * f_n * std::sqrt(w2) * dt;
    return (-c.mu_roll * k.r_eff * f_n / std::sqrt(w2)) * w;
  }
  static double energy(const PairCoeffs&, double, double, const Vec3*) { return 0.0; }
};

// Model C, elastic-plastic spring-dashpot (EPSD):
//   k_r  = 2.25 S_n mu_r^2 R*^2                       rolling stiffness (S_n: normal tangent stiffness)
//   M_k <- rotate(M_k) - k_r omega_r dt,  |M_k| <= M_m = mu_r R* F_n   spring, capped (plastic)
//   M_d  = -eta_r 2 sqrt(I_r k_r) omega_r             dashpot, off once the spring is at M_m
//   M_r  = M_k + M_d
// I_r = [1/(I_i + m_i r_i^2) + 1/(I_j + m_j r_j^2)]^-1 (Ai et al. eq. 14).
// A sphere on an incline stays at rest for tan(theta) < mu_r and rolls above.
// Dissipated over the step (as for the tangential spring, U_r = |M_k|^2 / (2 k_r)):
//   elastic   c_r |omega_r|^2 dt                   the dashpot
//   plastic   -M_r.omega_r dt - (U_r' - U_r)       work in not kept by the capped spring
struct EpsdRolling {
  static constexpr const char* kName = "epsd";
  static constexpr bool kHasHistory = true;
  static Vec3 moment(const PairCoeffs& c, const ContactKinematics& k, double f_n, double s_n, double dt,
                     Vec3* m_k, double& dissipated) {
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
      dissipated = -dot(mk, w) * dt - (kr > 0.0 ? 0.5 * (norm2(mk) - mk2_old) / kr : 0.0);
      return mk;
    }
    const double cr = c.rolling_damping * 2.0 * std::sqrt(k.i_eff * kr);
    dissipated = cr * norm2(w) * dt;
    return mk - cr * w;
  }
  static double energy(const PairCoeffs& c, double s_n, double r_eff, const Vec3* m_k) {
    const double kr = 2.25 * s_n * c.mu_roll * c.mu_roll * r_eff * r_eff;
    return kr > 0.0 ? 0.5 * norm2(*m_k) / kr : 0.0;
  }
};

}  // namespace augur::dem
