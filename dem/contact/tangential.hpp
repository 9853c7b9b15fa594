// Tangential (friction) laws.
#pragma once

#include <cmath>

#include "dem/contact/contact.hpp"
#include "dem/material.hpp"

namespace augur::dem {

// Mindlin no-slip spring with displacement history and a Coulomb limit
// (Mindlin 1949; Di Renzo & Di Maio 2004; YADE Law2_ScGeom_MindlinPhys_Mindlin).
//   xi  <- rotate(xi) + v_t dt             history turned into the current tangent plane
//   F_t  = -S_t xi - c_t v_t               spring (S_t from the normal law) + dashpot
//   |F_t| <= mu F                          Coulomb: at the limit F_t is scaled to mu F,
//   xi   = -F_t / S_t                      the spring alone carries it (dashpot off while sliding)
// F, the normal force that caps the friction, is the pair's choice (PairCoeffs::coulomb_total,
// dem/material.hpp CoulombLimit; the scenario's contact.coulomb_limit):
//   total    F = |F_load - c_n v_n|: the load-bearing normal force with the normal dashpot, as
//            LIGGGHTS (xmu * fabs(Fn), Fn = Fn_contact + Fn_damping) and LAMMPS (fabs(Fntot)).
//            The spring then holds mu |F_n| / S_t at the limit, and near separation, where
//            S_t ~ sqrt(delta) -> 0 while the dashpot's pull -c_n v_n ~ delta^(1/4) does not,
//            its energy (mu F_n)^2 / (2 S_t) has no bound: the forces are the peer codes', but
//            the energy tally's terms (the spring's change, spring_drop) become large
//            differences and the balance is not exact (an oblique impact's residual reached
//            400 x its energy at one step; docs/validation/contact_models.md).  F_load is the
//            cohesion piece's load (cohesion.hpp): the normal law's elastic force without
//            cohesion, with sjkr too (its attraction is not in the limit:
//            LIGGGHTS's tangential_reduce off), and F_JKR + 2 F_pull-off with jkr (Thornton &
//            Yin; LAMMPS's JKR takes fabs(Fne + 2 F_pulloff), the elastic force with no dashpot:
//            with jkr, `elastic` is LAMMPS's limit)
//   elastic  F = max(F_load, 0), the elastic force only, as YADE: the dashpot force is large
//            at first touch and negative (tension) before separation, but its impulse over a
//            contact is zero (c_n depends on the overlap only), so a sliding contact transmits
//            exactly mu times the normal impulse m*(1 + e) v_n, the rigid-body result (Chung &
//            Ooi tests 4-6, 8); the default.  With `total` the friction impulse is
//            mu int |F_n| dt instead, larger by the dashpot's share: O(1 - e) for an impact
// (a select, not a branch: the force loop vectorises with either).
// The spring, not spring + dashpot, is reset to the limit: resetting
// xi = -(F_t + c_t v_t)/S_t (LAMMPS form) stores a reversed spring whenever
// the dashpot alone exceeds the limit (first touch), which then pushes the
// contact along its slip direction as S_t grows with the overlap.
// Energy dissipated over the step (`dissipated`, J; dem/model.hpp EnergyLedger):
//   sticking  c_t v_t.v_t dt                        the dashpot (the spring's energy change is stored, U_t)
//   sliding   -F_t.v_t dt - (U_t' - U_t)            work in not kept by the capped spring: mu F x slip
// with U_t = 1/2 S_t |xi|^2 (the rotation keeps |xi|) and v_t the drift's
// velocity.  Velocity Verlet does a force's work at the mean of the drift
// velocities before and after it; the tally kernels add the second half,
// -1/2 dt F_d.dv with F_d (`f_diss`: F_t sliding, the dashpot -c_t v_t
// sticking) and dv the contact point's velocity change over the step from the
// net force on the particle (dem/forces.hpp).  Not counted here: the change of
// U_t with S_t at fixed xi (S_t grows with the overlap), which no force's work balances.
struct MindlinTangential {
  static constexpr const char* kName = "mindlin";
  static constexpr bool kHasHistory = true;

  // f_load: the elastic normal load (the cohesion piece's); f_total: f_load - c_n v_n (N)
  static Vec3 force(const PairCoeffs& c, double s_t, double c_t, double f_load, double f_total, const Vec3& n,
                    const Vec3& v_t, double dt, Vec3& xi, double& dissipated, Vec3& f_diss) {
    rotate_into_tangent_plane(xi, n);
    const double xi2_old = norm2(xi);
    xi += dt * v_t;
    Vec3 f_t = -s_t * xi - c_t * v_t;
    const double load = c.coulomb_total > 0.0 ? std::fabs(f_total) : f_load;
    const double limit = c.mu * (load > 0.0 ? load : 0.0);
    // at the limit (selects, not branches, so that the force loop vectorises)
    const double ft2 = norm2(f_t);
    const bool slip = ft2 > limit * limit;
    f_t *= slip ? limit / std::sqrt(ft2 > 0.0 ? ft2 : 1.0) : 1.0;
    const Vec3 reset = (s_t > 0.0 ? -1.0 / (s_t > 0.0 ? s_t : 1.0) : 0.0) * f_t;
    xi = {slip ? reset.x : xi.x, slip ? reset.y : xi.y, slip ? reset.z : xi.z};
    const double d_slip = -dot(f_t, v_t) * dt - 0.5 * s_t * (norm2(xi) - xi2_old);
    dissipated = slip ? d_slip : c_t * norm2(v_t) * dt;
    const Vec3 dashpot = -c_t * v_t;
    f_diss = {slip ? f_t.x : dashpot.x, slip ? f_t.y : dashpot.y, slip ? f_t.z : dashpot.z};
    return f_t;
  }
  static double energy(double s_t, const Vec3& xi) { return 0.5 * s_t * norm2(xi); }
};

// Frictionless contact.
struct NoTangential {
  static constexpr const char* kName = "none";
  static constexpr bool kHasHistory = false;
  static Vec3 force(const PairCoeffs&, double, double, double, double, const Vec3&, const Vec3&, double, Vec3&,
                    double& dissipated, Vec3& f_diss) {
    dissipated = 0;
    f_diss = {};
    return {};
  }
  static double energy(double, const Vec3&) { return 0.0; }
};

}  // namespace augur::dem
