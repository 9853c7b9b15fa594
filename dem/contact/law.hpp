// A contact law is composed from five pieces chosen by name at run time
// (LAMMPS GRANULAR style): normal elasticity, damping, tangential friction,
// rolling resistance and cohesion.  The composition is resolved once per run into one
// compiled kernel (see registry.hpp), never per contact.
#pragma once

#include <type_traits>

#include "dem/contact/cohesion.hpp"
#include "dem/contact/contact.hpp"
#include "dem/contact/damping.hpp"
#include "dem/contact/normal.hpp"
#include "dem/contact/rolling.hpp"
#include "dem/contact/tangential.hpp"

namespace augur::dem {

template <class NormalT, class DampingT, class TangentialT, class RollingT, class CohesionT>
struct ContactLaw {
  using Normal = NormalT;
  using Damping = DampingT;
  using Tangential = TangentialT;
  using Rolling = RollingT;
  using Cohesion = CohesionT;
  static_assert(Cohesion::template kComposesWith<Normal>);
  static constexpr bool kTangentialHistory = Tangential::kHasHistory;
  static constexpr int kRollingSlots = Rolling::kHistorySlots;  // history moments per contact
  static constexpr bool kRollingHistory = kRollingSlots > 0;
  static_assert(kRollingSlots <= 2, "the batches hold at most two rolling moments per contact");
  static constexpr int kCohesionHistory = Cohesion::kHistorySize;  // doubles per contact
  static_assert(kCohesionHistory <= 1, "the engine stores at most one double per contact for the cohesion piece");
  static constexpr bool kTension = Cohesion::kTension;  // contacts persist at negative overlap
  static constexpr bool kNeedsInertia = std::is_same_v<Rolling, EpsdRolling>;
  static constexpr bool kHasRolling = !std::is_same_v<Rolling, NoRolling>;
  static constexpr bool kNeedsSpin = Rolling::kNeedsSpin;  // ContactKinematics' w_i, w_j, arms, inverse inertias
  static_assert(Tangential::kHasHistory || std::is_same_v<Rolling, NoRolling>, "rolling resistance needs friction");
  static constexpr bool kNeedsRadiusSum = Cohesion::kNeedsRadiusSum;

  // Force and moments on i for one contact; updates the contact's history.
  static ContactForce eval(const PairCoeffs& c, const ContactKinematics& k, double dt, ContactHistory h) {
    // normal: elastic (with cohesion) + dashpot
    const CohesiveNormal cn = Cohesion::template normal<Normal>(c, k, dt, h.cohesion);
    if constexpr (kTension) {
      if (cn.broken) return broken(c, k, h, cn);
    }
    const NormalOut& no = cn.no;
    const double v_n = dot(k.v_rel, k.n);
    const double c_n = Damping::template coeff<Normal>(c, k.m_eff, no.s_n);
    const double f_n = no.f_el - c_n * v_n;
    // tangential: spring-dashpot with Coulomb limit
    const Vec3 v_t = k.v_rel - v_n * k.n;
    Vec3 f_t, f_dt;
    double d_t = 0;
    if constexpr (kTangentialHistory) {
      // every registered dashpot has c ~ sqrt(S m*), so c_t = c_n sqrt(S_t/S_n), a constant of the pair
      const double c_t = c_n * Normal::tangential_damping_ratio(c);
      const double xi2 = norm2(*h.xi);  // the rotation into the tangent plane keeps |xi|
      // Coulomb limit on the normal load: elastic (cn.f_load), or total, with the dashpot
      // (tangential.hpp): f_n with the cohesion piece's load for the elastic force (f_n itself
      // without cohesion: no second product c_n v_n, so the elastic limit's rounding is as before)
      f_t = Tangential::force(c, no.s_t, c_t, cn.f_load, f_n + (cn.f_load - no.f_el), k.n, v_t, dt, *h.xi, d_t, f_dt);
      // the spring's energy 1/2 S_t xi^2 also changes with S_t(delta) at fixed xi, without any
      // force's work (Mindlin with an overlap-dependent S_t): counted against the dissipation
      d_t += Cohesion::template spring_drop<Normal>(0.5 * xi2, cn, k, v_n, dt);
    }
    // rolling resistance (its limit mu_r R* F_n on the elastic normal load, the cohesion piece's,
    // cohesion.hpp, whichever force the Coulomb limit takes)
    RollingOut ro;
    if constexpr (kHasRolling) {
      // a rolling spring whose stiffness follows S_n (EPSD) changes its energy at a fixed
      // moment without any work: booked against the stiffness of the step before, S_n at the
      // overlap before the drift, delta + v_n dt (exact but for the tangential drift's
      // second-order share; JKR keeps the last contact radius)
      double d_k = 0;
      if constexpr (requires { Rolling::stiffness_drop(c, 0.0, 0.0, 0.0, h.m_roll); }) {
        double s_n_old = 0;
        if constexpr (kTension) s_n_old = cn.s_n_old;
        else {
          const double delta_old = k.delta + v_n * dt;
          s_n_old = delta_old > 0.0 ? Normal::eval(c, k.r_eff, delta_old).s_n : 0.0;
        }
        d_k = Rolling::stiffness_drop(c, k.r_eff, s_n_old, no.s_n, h.m_roll);
      }
      ro = Rolling::moment(c, k, f_t, cn.f_load, no.s_n, dt, h.m_roll);
      ro.d += d_k;
    }
    // dashpot power c_n v_n^2 at the drift's v_n (the kernels add the step's other half, as for friction)
    double d_n = c_n * v_n * v_n * dt;
    if constexpr (kTension) d_n += cn.d_jump;  // the jump of the force at formation (cohesion.hpp)
    return {f_n * k.n + f_t, f_t, ro.m_i, ro.m_j, f_n, d_n, d_t, ro.d, -c_n * v_n, f_dt, ro.md_i, ro.md_j};
  }

  // A contact in tension that broke this step: no force; the energy its springs
  // held is lost, and the history is cleared.
  static ContactForce broken(const PairCoeffs& c, const ContactKinematics& k, ContactHistory h, const CohesiveNormal& cn) {
    ContactForce cf;
    cf.d_n = cn.d_jump;
    if constexpr (kTangentialHistory) {
      cf.d_t = Tangential::energy(cn.s_t_old, *h.xi);
      *h.xi = {};
    }
    if constexpr (kRollingHistory) {
      cf.d_r = Rolling::energy(c, cn.s_n_old, k.r_eff, h.m_roll);
      for (int q = 0; q < kRollingSlots; ++q) h.m_roll[q] = {};
    }
    return cf;
  }

  // Elastic energy stored in one contact (normal with cohesion + tangential + rolling springs), J.
  // inv_r_sum: 1 / (R_i + R_j), 0 against a wall.
  static double energy(const PairCoeffs& c, double r_eff, double inv_r_sum, double delta, const Vec3* xi,
                       const Vec3* m_roll) {
    const NormalOut no = Cohesion::template state<Normal>(c, r_eff, inv_r_sum, delta);
    double u = Cohesion::template energy<Normal>(c, r_eff, inv_r_sum, delta);
    if constexpr (kTangentialHistory) u += Tangential::energy(no.s_t, *xi);
    if constexpr (kRollingHistory) u += Rolling::energy(c, no.s_n, r_eff, m_roll);
    return u;
  }
};

}  // namespace augur::dem
