// Normal elastic laws: force, tangent stiffness, and the stiffness the
// tangential law uses.
#pragma once

#include <cmath>

#include "dem/material.hpp"

namespace augur::dem {

struct NormalOut {
  double f_el = 0;  // elastic normal force (N)
  double s_n = 0;   // normal tangent stiffness dF/d(delta) (N/m)
  double s_t = 0;   // tangential stiffness for the tangential law (N/m)
};

// Hertz (1882), Mindlin (1949); the EDEM / LIGGGHTS "hertz" form.
//   a   = sqrt(R* delta)                  contact radius
//   F_n = 4/3 E* sqrt(R*) delta^{3/2}     = 4/3 E* a delta
//   S_n = dF_n/d delta = 2 E* a
//   S_t = 8 G* a                          (Mindlin no-slip tangential stiffness)
//   U_n = 8/15 E* sqrt(R*) delta^{5/2}    stored elastic energy
// Restitution damping factor 2 sqrt(5/6) (Tsuji et al. 1992 form, as in EDEM).
struct HertzNormal {
  static constexpr const char* kName = "hertz";
  static constexpr double kDampingFactor = 1.8257418583505538;  // 2 sqrt(5/6)

  static NormalOut eval(const PairCoeffs& c, double r_eff, double delta) {
    const double a = std::sqrt(r_eff * delta);
    return {(4.0 / 3.0) * c.E_star * a * delta, 2.0 * c.E_star * a, 8.0 * c.G_star * a};
  }
  // sqrt(S_t / S_n) = sqrt(4 G* / E*), precomputed
  static double tangential_damping_ratio(const PairCoeffs& c) { return c.damping_ratio_t_hertz; }
  // dS_t / d delta = S_t / (2 delta): the tangential spring's energy change with the overlap
  static double tangential_stiffness_rate(const NormalOut& no, double inv_delta) { return 0.5 * no.s_t * inv_delta; }
  static double energy(const PairCoeffs& c, double r_eff, double delta) {
    return (8.0 / 15.0) * c.E_star * std::sqrt(r_eff) * delta * delta * std::sqrt(delta);
  }
};

// Linear spring (Cundall & Strack 1979), for comparison with Hertz.
//   F_n = k_n delta,  S_n = k_n,  S_t = k_t (default 2/7 k_n),  U_n = 1/2 k_n delta^2
// Restitution damping factor 2: c_n = 2 |beta| sqrt(k_n m*) gives e exactly.
struct HookeNormal {
  static constexpr const char* kName = "hooke";
  static constexpr double kDampingFactor = 2.0;

  static NormalOut eval(const PairCoeffs& c, double /*r_eff*/, double delta) {
    return {c.kn * delta, c.kn, c.kt};
  }
  // sqrt(S_t / S_n) = sqrt(k_t / k_n), precomputed
  static double tangential_damping_ratio(const PairCoeffs& c) { return c.damping_ratio_t_hooke; }
  static double tangential_stiffness_rate(const NormalOut&, double) { return 0.0; }
  static double energy(const PairCoeffs& c, double /*r_eff*/, double delta) {
    return 0.5 * c.kn * delta * delta;
  }
};

}  // namespace augur::dem
