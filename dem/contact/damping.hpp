// Viscous contact damping.
#pragma once

#include <cmath>

#include "dem/material.hpp"

namespace augur::dem {

// Restitution-based damping, the EDEM / LIGGGHTS form (Tsuji et al. 1992;
// EDEM 2011 theory reference; LIGGGHTS model hertz, tangential history):
//   beta = ln e / sqrt(ln^2 e + pi^2)
//   c    = -k_d beta sqrt(S m*)        for the normal (S = S_n) and tangential (S = S_t) dashpots
//   F_d  = -c v
// with k_d = 2 sqrt(5/6) for Hertz (velocity-independent restitution equal to
// e, checked by Chung & Ooi test 3) and k_d = 2 for the linear spring.
struct RestitutionDamping {
  static constexpr const char* kName = "restitution";
  template <class Normal>
  static double coeff(const PairCoeffs& c, double m_eff, double stiffness) {
    return -Normal::kDampingFactor * c.beta * std::sqrt(stiffness * m_eff);
  }
};

// No viscous dissipation (elastic contacts).
struct NoDamping {
  static constexpr const char* kName = "none";
  template <class Normal>
  static double coeff(const PairCoeffs&, double, double) { return 0.0; }
};

}  // namespace augur::dem
