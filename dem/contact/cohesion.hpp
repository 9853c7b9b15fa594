// Cohesion: the attraction between touching surfaces, the fifth piece of a
// contact law.  A piece takes the normal law's elastic output and returns it
// with its attraction, the stiffnesses the dashpots and springs use, and the
// normal load of the Coulomb and rolling limits.
//
// What a piece declares (dem/contact/law.hpp reads it):
//   kHistorySize     doubles the engine stores per contact for it (0 or 1)
//   kTension         its contacts persist at negative overlap (a contact then
//                    lives while its history says so, down to the overlap its
//                    normal() reports as broken); reach() bounds that distance
//   kNeedsRadiusSum  it reads ContactKinematics::inv_r_sum
//   kComposesWith<N> the normal laws it composes with
// and its coefficients are PairCoeffs fields, per pair of materials
// (interactions: in the scenario, docs/scenario_format.md).
//
// Energy (dem/model.hpp EnergyLedger): each piece's force is conservative;
// its potential is part of the contact's elastic energy (Law::energy), so the
// balance needs no term of its own.  A JKR contact loses the energy it holds
// when it breaks (the hysteresis of the JKR cycle): that, and the velocity
// Verlet step's error at the jumps of its force (at formation and at break),
// are tallied as normal dissipation.
#pragma once

#include <algorithm>
#include <cmath>
#include <type_traits>

#include "dem/contact/contact.hpp"
#include "dem/contact/normal.hpp"
#include "dem/material.hpp"

namespace augur::dem {

// The normal law's output as the cohesion piece leaves it, for one contact.
struct CohesiveNormal {
  NormalOut no;       // elastic normal force, cohesion included (N); stiffnesses of dashpots and springs (N/m)
  double f_load = 0;  // normal load of the Coulomb and rolling limits (N)
  // pieces with contacts in tension (kTension) only
  bool broken = false;              // the contact broke this step: no force, history cleared
  double s_n_old = 0, s_t_old = 0;  // the stiffnesses of the last step (N/m): the springs' energy lost at a break
  double d_jump = 0;                // energy taken from the contact by the jump of its force this step (J)
};

// No cohesion: the normal law as it is.
struct NoCohesion {
  static constexpr const char* kName = "none";
  static constexpr int kHistorySize = 0;
  static constexpr bool kTension = false;
  static constexpr bool kNeedsRadiusSum = false;
  template <class Normal>
  static constexpr bool kComposesWith = true;

  template <class Normal>
  static CohesiveNormal normal(const PairCoeffs& c, const ContactKinematics& k, double /*dt*/, double* /*hist*/) {
    CohesiveNormal cn;
    cn.no = Normal::eval(c, k.r_eff, k.delta);
    cn.f_load = cn.no.f_el;
    return cn;
  }
  // -dS_t over the step times 1/2 xi^2: the tangential spring's energy change without work (law.hpp)
  template <class Normal>
  static double spring_drop(double half_xi2, const CohesiveNormal& cn, const ContactKinematics& k, double v_n, double dt) {
    return half_xi2 * Normal::tangential_stiffness_rate(cn.no, k.inv_delta) * v_n * dt;
  }
  // the normal state and energy at overlap delta (the energy kernel)
  template <class Normal>
  static NormalOut state(const PairCoeffs& c, double r_eff, double /*inv_r_sum*/, double delta) {
    return Normal::eval(c, r_eff, delta);
  }
  template <class Normal>
  static double energy(const PairCoeffs& c, double r_eff, double /*inv_r_sum*/, double delta) {
    return Normal::energy(c, r_eff, delta);
  }
  // separation beyond touching at which a contact of effective radius r_eff may still hold (m)
  static double reach(const PairCoeffs&, double) { return 0.0; }
};

// Simplified JKR (LIGGGHTS cohesion_model sjkr; Johnson, Kendall & Roberts 1971
// simplified to a constant stress): while the surfaces overlap, an attraction
// of the cohesion energy density k_c over the area of the overlap circle,
//   F_c = -k_c A,   A = pi a^2,
//   a^2 = [(R_i+R_j)^2 - d^2][d^2 - (R_i-R_j)^2] / (4 d^2)    the circle where the spheres' surfaces cross
//       = delta (2 - delta u)(4 R* - 2 delta + delta^2 u) / (4 (1 - delta u)^2),  u = 1/(R_i+R_j)
//       = delta (2R - delta) against a wall (u = 0)                                (d = R_i + R_j - delta)
//   U_c = -k_c pi I,  I = int_0^delta a^2 = delta^2 (12 R* - 4 delta + delta^2 u) / (12 (1 - delta u))
// k_c in J/m^3 (= Pa).  The force vanishes at touch, so no energy is lost.  As
// in LIGGGHTS by default (tangential_reduce off: its normal force Fn is left
// as the normal model made it), the Coulomb and rolling limits take the normal
// law's elastic force, not reduced by the attraction;
// the dashpots keep the normal law's stiffness.
struct SjkrCohesion {
  static constexpr const char* kName = "sjkr";
  static constexpr int kHistorySize = 0;
  static constexpr bool kTension = false;
  static constexpr bool kNeedsRadiusSum = true;
  template <class Normal>
  static constexpr bool kComposesWith = true;

  // a^2 of the overlap circle (m^2)
  static double circle_radius2(double r_eff, double inv_r_sum, double delta) {
    const double du = delta * inv_r_sum;
    return delta * (2.0 - du) * (4.0 * r_eff - 2.0 * delta + delta * du) / (4.0 * (1.0 - du) * (1.0 - du));
  }
  // int_0^delta a^2 (m^3)
  static double circle_radius2_integral(double r_eff, double inv_r_sum, double delta) {
    const double du = delta * inv_r_sum;
    return delta * delta * (12.0 * r_eff - 4.0 * delta + delta * du) / (12.0 * (1.0 - du));
  }

  template <class Normal>
  static CohesiveNormal normal(const PairCoeffs& c, const ContactKinematics& k, double, double*) {
    CohesiveNormal cn;
    cn.no = Normal::eval(c, k.r_eff, k.delta);
    cn.f_load = cn.no.f_el;
    cn.no.f_el -= c.cohesion_pi * circle_radius2(k.r_eff, k.inv_r_sum, k.delta);
    return cn;
  }
  template <class Normal>
  static double spring_drop(double half_xi2, const CohesiveNormal& cn, const ContactKinematics& k, double v_n, double dt) {
    return half_xi2 * Normal::tangential_stiffness_rate(cn.no, k.inv_delta) * v_n * dt;
  }
  template <class Normal>
  static NormalOut state(const PairCoeffs& c, double r_eff, double, double delta) {
    return Normal::eval(c, r_eff, delta);
  }
  template <class Normal>
  static double energy(const PairCoeffs& c, double r_eff, double inv_r_sum, double delta) {
    return Normal::energy(c, r_eff, delta) - c.cohesion_pi * circle_radius2_integral(r_eff, inv_r_sum, delta);
  }
  static double reach(const PairCoeffs&, double) { return 0.0; }
};

// Johnson, Kendall & Roberts (1971), Proc. R. Soc. Lond. A 324, 301-313; K. L.
// Johnson, Contact Mechanics (1985) 5.5; D. Maugis, Contact, Adhesion and
// Rupture of Elastic Solids (2000) 3.  gamma (J/m^2) is the work of adhesion,
// the energy per area to part the surfaces (twice each surface's energy for
// like surfaces; a code taking a surface energy per surface, with pull-off
// 3 pi gamma_s R*, takes gamma/2).  With the contact radius a,
//   delta = a^2/R* - sqrt(2 pi gamma a / E*)
//   F     = 4 E* a^3 / (3 R*) - sqrt(8 pi gamma E* a^3)             (> 0 repulsive)
// In a0 = (2 pi gamma R*^2 / E*)^(1/3) (the radius at delta = 0), sigma = sqrt(a/a0),
// Delta = delta R*/a0^2 the relation is Delta = sigma^4 - sigma and F = pi gamma R* (8/3 sigma^6 - 4 sigma^3):
//   pull-off   the largest tension, F = -3/2 pi gamma R* at sigma^3 = 3/4
//   break      where dDelta/dsigma = 0: sigma_c = 4^(-1/3), delta_c = -(3/4) (pi^2 gamma^2 R* / E*^2)^(1/3),
//              F = -5/6 pi gamma R*; the contact holds from touch (delta = 0) down to delta_c
//   a(delta)   the stable branch sigma >= sigma_c, in closed form (Ferrari: the resolvent cubic
//              8 m^3 + 8 Delta m - 1 = 0 has one real root for Delta >= Delta_c, taken without cancellation;
//              sigma = (w + sqrt(2/w - w^2))/2, w = sqrt(2 m)); where the correction is below rounding
//              (Delta > 1e30, gamma = 0) a = sqrt(R* delta), Hertz
//   energy     U = int_0^delta F = 8/15 E* a^5/R*^2 - 2/3 sqrt(8 pi gamma E*) a^{7/2}/R* + pi gamma (a^2 + 3/5 a0^2)
//              = pi gamma a0^2 (16/15 sigma^10 - 8/3 sigma^7 + sigma^4 + 3/5): 0 at touch (the reference), and
//              the energy held at delta_c, 0.663 pi gamma a0^2, is lost when the contact breaks
//   stiffness  the dashpots and springs take Hertz's at the contact radius, S_n = 2 E* a, S_t = 8 G* a
//              (dF/ddelta is infinite at delta_c)
//   limits     Coulomb and rolling limits on F + 2 F_c, F_c = 3/2 pi gamma R* (Thornton & Yin 1991, as LAMMPS):
//              an adhesive contact resists sliding in tension, down to the break
// History: the contact radius a of the last evaluation (m), 0 when not in contact.
// A contact forms when the surfaces touch (delta >= 0) and breaks below delta_c.
// Tally (kTally): at formation and at break the force jumps (0 to -4/3 pi gamma R*
// at touch, -5/6 pi gamma R* to 0 at break), and the step's kinetic-energy change
// through it differs from the change of U: the difference is tallied as normal
// dissipation, with U of the last step at a break, so that the balance closes
// (the break's share is the hysteresis loss; at formation it averages to zero).
// Composes with the Hertz normal law only (the theory is Hertz's with adhesion).
struct JkrCohesion {
  static constexpr const char* kName = "jkr";
  static constexpr int kHistorySize = 1;
  static constexpr bool kTension = true;
  static constexpr bool kNeedsRadiusSum = false;
  template <class Normal>
  static constexpr bool kComposesWith = std::is_same_v<Normal, HertzNormal>;

  static constexpr double kSigmaBreak = 0.62996052494743658;   // 4^(-1/3)
  static constexpr double kDeltaBreak = -0.47247039371057744;  // -(3/4) 4^(-1/3), Delta at the break

  // sigma(Delta) on the stable branch, Delta >= Delta_c
  static double sigma(double D) {
    const double S = std::sqrt(std::max(1.0 / 256.0 + D * D * D / 27.0, 0.0));
    const double u = std::cbrt(1.0 / 16.0 + S);
    const double v = -D / (3.0 * u);                 // v^3 = 1/16 - S
    const double m = 0.125 / (u * u - u * v + v * v);  // u + v = (u^3 + v^3) / (u^2 - uv + v^2)
    const double w = std::sqrt(2.0 * m);
    return 0.5 * (w + std::sqrt(std::max(2.0 / w - w * w, 0.0)));
  }
  // a0 = (2 pi gamma R*^2 / E*)^(1/3) (m)
  static double zero_load_radius(const PairCoeffs& c, double r_eff) { return std::cbrt(c.jkr_a0_cube_per_r2 * r_eff * r_eff); }
  // contact radius at overlap delta (m), delta clamped to the break
  static double contact_radius(double r_eff, double a0, double delta) {
    const double D = delta * r_eff / (a0 * a0);
    const bool hertz = !(D <= 1e30);
    const double s = sigma(hertz ? 0.0 : std::max(D, kDeltaBreak));
    return hertz ? std::sqrt(r_eff * std::max(delta, 0.0)) : a0 * s * s;
  }
  static double force(const PairCoeffs& c, double r_eff, double a) {
    return (4.0 / 3.0) * c.E_star * a * a * a / r_eff - c.jkr_adhesion * a * std::sqrt(a);
  }
  static double energy_at(const PairCoeffs& c, double r_eff, double a0, double a) {
    const double a2 = a * a;
    return (8.0 / 15.0) * c.E_star * a2 * a2 * a / (r_eff * r_eff) - (2.0 / 3.0) * c.jkr_adhesion * a2 * a * std::sqrt(a) / r_eff +
           c.pi_gamma * (a2 + 0.6 * a0 * a0);
  }

  template <class Normal>
  static CohesiveNormal normal(const PairCoeffs& c, const ContactKinematics& k, double dt, double* hist) {
    const double R = k.r_eff;
    const double a_old = hist[0];
    const double a0 = zero_load_radius(c, R);
    const double a = contact_radius(R, a0, k.delta);
    const double f = force(c, R, a);
    CohesiveNormal cn;
    cn.broken = k.delta < kDeltaBreak * a0 * a0 / R;  // only a contact in tension gets here below touch
    cn.no = {f, 2.0 * c.E_star * a, 8.0 * c.G_star * a};
    cn.f_load = f + 2.0 * c.jkr_pull_off_per_r * R;
    cn.s_n_old = 2.0 * c.E_star * a_old;
    cn.s_t_old = 8.0 * c.G_star * a_old;
    // the jumps: the half kicks' work h F (v_n +- h F / 2m*) against U's change (v_n: the drift's velocity)
    const double h = 0.5 * dt;
    const double v_n = dot(k.v_rel, k.n);
    if (cn.broken) {
      const double f_old = force(c, R, a_old);
      cn.d_jump = energy_at(c, R, a0, a_old) - h * f_old * (v_n - 0.5 * h * f_old * k.inv_m_eff);
    } else if (!(a_old > 0.0) && dt > 0.0) {  // (not a contact found in place: refresh_forces, dt = 0)
      cn.d_jump = -(h * f * (v_n + 0.5 * h * f * k.inv_m_eff) + energy_at(c, R, a0, a));
    }
    hist[0] = cn.broken ? 0.0 : a;
    return cn;
  }
  // -dS_t over the step (S_t = 8 G* a, from the last step's a) times 1/2 xi^2
  template <class Normal>
  static double spring_drop(double half_xi2, const CohesiveNormal& cn, const ContactKinematics&, double, double) {
    return half_xi2 * (cn.s_t_old - cn.no.s_t);
  }
  template <class Normal>
  static NormalOut state(const PairCoeffs& c, double r_eff, double, double delta) {
    const double a = contact_radius(r_eff, zero_load_radius(c, r_eff), delta);
    return {force(c, r_eff, a), 2.0 * c.E_star * a, 8.0 * c.G_star * a};
  }
  template <class Normal>
  static double energy(const PairCoeffs& c, double r_eff, double, double delta) {
    const double a0 = zero_load_radius(c, r_eff);
    return energy_at(c, r_eff, a0, contact_radius(r_eff, a0, delta));
  }
  // |delta_c| = (3/4) (pi^2 gamma^2 R* / E*^2)^(1/3)
  static double reach(const PairCoeffs& c, double r_eff) {
    const double a0 = zero_load_radius(c, r_eff);
    return r_eff > 0 ? -kDeltaBreak * a0 * a0 / r_eff : 0.0;
  }
};

}  // namespace augur::dem
