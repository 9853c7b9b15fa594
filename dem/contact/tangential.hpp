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
//   |F_t| <= mu F_el                       Coulomb: at the limit F_t is scaled to mu F_el,
//   xi   = -F_t / S_t                      the spring alone carries it (dashpot off while sliding)
// F_el is the elastic normal force (the caller passes it), as in YADE: the
// dashpot force is large at first touch and negative (tension) before
// separation, but its impulse over a contact is zero (c_n depends on the
// overlap only), so a sliding contact transmits exactly mu times the normal
// impulse m*(1 + e) v_n, the rigid-body result (Chung & Ooi tests 4-6, 8).
// The spring, not spring + dashpot, is reset to the limit: resetting
// xi = -(F_t + c_t v_t)/S_t (LAMMPS form) stores a reversed spring whenever
// the dashpot alone exceeds the limit (first touch), which then pushes the
// contact along its slip direction as S_t grows with the overlap.
struct MindlinTangential {
  static constexpr const char* kName = "mindlin";
  static constexpr bool kHasHistory = true;

  static Vec3 force(const PairCoeffs& c, double s_t, double c_t, double f_n_elastic, const Vec3& n,
                    const Vec3& v_t, double dt, Vec3& xi) {
    rotate_into_tangent_plane(xi, n);
    xi += dt * v_t;
    Vec3 f_t = -s_t * xi - c_t * v_t;
    const double limit = c.mu * (f_n_elastic > 0.0 ? f_n_elastic : 0.0);
    // at the limit (selects, not branches, so that the force loop vectorises)
    const double ft2 = norm2(f_t);
    const bool slip = ft2 > limit * limit;
    f_t *= slip ? limit / std::sqrt(ft2 > 0.0 ? ft2 : 1.0) : 1.0;
    const Vec3 reset = (s_t > 0.0 ? -1.0 / (s_t > 0.0 ? s_t : 1.0) : 0.0) * f_t;
    xi = {slip ? reset.x : xi.x, slip ? reset.y : xi.y, slip ? reset.z : xi.z};
    return f_t;
  }
  static double energy(double s_t, const Vec3& xi) { return 0.5 * s_t * norm2(xi); }
};

// Frictionless contact.
struct NoTangential {
  static constexpr const char* kName = "none";
  static constexpr bool kHasHistory = false;
  static Vec3 force(const PairCoeffs&, double, double, double, const Vec3&, const Vec3&, double, Vec3&) {
    return {};
  }
  static double energy(double, const Vec3&) { return 0.0; }
};

}  // namespace augur::dem
