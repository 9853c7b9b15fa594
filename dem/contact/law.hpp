// A contact law is composed from four pieces chosen by name at run time
// (LAMMPS GRANULAR style): normal elasticity, damping, tangential friction and
// rolling resistance.  The composition is resolved once per run into one
// compiled kernel (see registry.hpp), never per contact.
#pragma once

#include <type_traits>

#include "dem/contact/contact.hpp"
#include "dem/contact/damping.hpp"
#include "dem/contact/normal.hpp"
#include "dem/contact/rolling.hpp"
#include "dem/contact/tangential.hpp"

namespace augur::dem {

template <class NormalT, class DampingT, class TangentialT, class RollingT>
struct ContactLaw {
  using Normal = NormalT;
  using Damping = DampingT;
  using Tangential = TangentialT;
  using Rolling = RollingT;
  static constexpr bool kTangentialHistory = Tangential::kHasHistory;
  static constexpr bool kRollingHistory = Rolling::kHasHistory;
  static constexpr bool kNeedsInertia = std::is_same_v<Rolling, EpsdRolling>;

  // Force and moments on i for one contact; updates the contact's history.
  static ContactForce eval(const PairCoeffs& c, const ContactKinematics& k, double dt, ContactHistory h) {
    // normal: elastic + dashpot
    const NormalOut no = Normal::eval(c, k.r_eff, k.delta);
    const double v_n = dot(k.v_rel, k.n);
    const double c_n = Damping::template coeff<Normal>(c, k.m_eff, no.s_n);
    const double f_n = no.f_el - c_n * v_n;
    // tangential: spring-dashpot with Coulomb limit
    const Vec3 v_t = k.v_rel - v_n * k.n;
    Vec3 f_t;
    double d_t = 0;
    if constexpr (kTangentialHistory) {
      // every registered dashpot has c ~ sqrt(S m*), so c_t = c_n sqrt(S_t/S_n), a constant of the pair
      const double c_t = c_n * Normal::tangential_damping_ratio(c);
      const double kick = (1.75 * dt) * k.inv_m_eff;  // solid spheres: contact-point mobility 1/m + R^2/I = 3.5/m
      const double xi2 = norm2(*h.xi);  // the rotation into the tangent plane keeps |xi|
      f_t = Tangential::force(c, no.s_t, c_t, no.f_el, k.n, v_t, dt, kick, *h.xi, d_t);  // Coulomb limit on the elastic force
      // the spring's energy 1/2 S_t xi^2 also changes with S_t(delta) at fixed xi, without any
      // force's work (Mindlin with an overlap-dependent S_t): counted against the dissipation
      d_t += 0.5 * xi2 * Normal::tangential_stiffness_rate(no, k.inv_delta) * v_n * dt;
    }
    // rolling resistance
    Vec3 m_roll;
    double d_r = 0;
    // (its limit mu_r R* F_n, like the Coulomb limit, on the elastic normal force)
    if constexpr (!std::is_same_v<Rolling, NoRolling>) m_roll = Rolling::moment(c, k, no.f_el, no.s_n, dt, h.m_roll, d_r);
    // dashpot power c_n v_n^2, v_n advanced to the end of the step by this contact's half kick
    const double d_n = c_n * v_n * (v_n + (0.5 * dt) * k.inv_m_eff * f_n) * dt;
    return {f_n * k.n + f_t, f_t, m_roll, f_n, d_n, d_t, d_r};
  }

  // Elastic energy stored in one contact (normal + tangential + rolling springs), J.
  static double energy(const PairCoeffs& c, double r_eff, double delta, const Vec3* xi, const Vec3* m_roll) {
    const NormalOut no = Normal::eval(c, r_eff, delta);
    double u = Normal::energy(c, r_eff, delta);
    if constexpr (kTangentialHistory) u += Tangential::energy(no.s_t, *xi);
    if constexpr (kRollingHistory) u += Rolling::energy(c, no.s_n, r_eff, m_roll);
    return u;
  }
};

}  // namespace augur::dem
