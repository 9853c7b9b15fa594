// Contact with a curved wall (issue 10 item 6: "contact with a concave wall, R* of a sphere
// inside a cylinder", untested).  A sphere touching a cylinder has two relative radii, R' =
// 1/(1/R - kappa) across the axis (kappa = +1/r_c inside, concave; -1/r_c outside, convex)
// and R along it; Hertz's load-overlap law for the elliptic contact is that of a sphere of
// the equivalent radius R_e = sqrt(R' R) to within Johnson's ellipticity factor F_2 (Contact
// Mechanics, 1985, eq. 4.25 and Fig. 4.4: 1 - F_2 = ((B/A)^0.0602 - 1)^1.456 = 0.3 % in load at
// B/A = 4/3, 0.2 % in the overlap).  A sphere resting under gravity at the bottom of a drum, on
// top of a shaft, in a tube's bore and on its outer face, R kappa = +-1/4: the overlap must be
// Hertz's with R_e within 0.5 % (the ellipticity's 0.2 % and the rest's residual); a wall
// taken as flat (R* = R, as Augur had it) is off by +4.9 % (drum) and -3.7 % (shaft).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "dem/simulation.hpp"

using namespace augur;
using namespace augur::dem;

namespace {

constexpr double kR = 0.005, kRho = 2500, kE = 1e7, kNu = 0.3, kG = 9.81;

struct Case {
  const char* name;
  Wall wall;
  double z0;     // the sphere's centre on the axis' vertical, touching
  double kappa;  // the curvature across the contact, from the sphere
};

double resting_overlap(const Case& k) {
  Model m;
  Interaction in;
  in.friction = 0.5;
  in.restitution = 0.2;
  m.materials.add(Material{"glass", kE, kNu, kRho}, in);
  m.materials.add(Material{"steel", 2e11, 0.3, 7800}, in);
  m.materials.set_all_interactions(in);
  m.gravity_m_s2 = {0, 0, -kG};
  m.dt_s = 1e-5;
  m.max_radius_m = kR;
  m.domain.lo = {-0.05, -0.05, -0.05};
  m.domain.hi = {0.05, 0.05, 0.05};
  m.walls.push_back(k.wall);
  Simulation s(m, 1);
  s.add_particle(0, kR, {0, 0, k.z0});
  s.run(40000);  // 0.4 s: the bounces have died out
  const Particles& P = s.state().particles;
  EXPECT_LT(norm(P.v[0]), 1e-6) << k.name << ": at rest";
  EXPECT_EQ(P.x[0].x, 0.0) << k.name << ": on the vertical through the axis";
  const double rho = std::hypot(P.x[0].x, P.x[0].z);
  const double surface = k.kappa > 0 ? 1 / k.kappa : -1 / k.kappa;  // the touched surface's radius
  return kR - std::fabs(rho - surface);
}

}  // namespace

TEST(CurvedWalls, RestingOverlapIsHertzWithTheWallsCurvature) {
  const double rc = 4 * kR;  // R kappa = 1/4
  const double rt = 4 * kR + 0.5e-3, t = 1e-3;  // a tube of 1 mm wall: bore 4 R, outer face 4 R + 1 mm
  Wall drum = Wall::cylinder("drum", {0, 0, 0}, {0, 1, 0}, rc, true, 1);
  Wall shaft = Wall::cylinder("shaft", {0, 0, 0}, {0, 1, 0}, rc, false, 1);
  Wall bore = Wall::cylinder("tube", {0, 0, 0}, {0, 1, 0}, rt, true, 1);
  bore.thickness = t;
  bore.extent_lo = -0.04, bore.extent_hi = 0.04;
  Wall outer = bore;
  const double ro = rt + 0.5 * t;
  const Case cases[] = {{"drum (concave)", drum, -(rc - kR), 1 / rc},
                        {"shaft (convex)", shaft, rc + kR, -1 / rc},
                        {"tube bore (concave)", bore, -(rc - kR), 1 / rc},
                        {"tube outer face (convex)", outer, ro + kR, -1 / ro}};
  Model probe;
  probe.materials.add(Material{"glass", kE, kNu, kRho});
  probe.materials.add(Material{"steel", 2e11, 0.3, 7800});
  const double e_star = probe.materials.pair(0, 1).E_star;
  const double weight = kRho * 4.0 / 3.0 * std::numbers::pi * kR * kR * kR * kG;
  auto hertz = [&](double r_e) { return std::pow(3 * weight / (4 * e_star * std::sqrt(r_e)), 2.0 / 3.0); };
  for (const Case& k : cases) {
    const double r_e = std::sqrt(kR / (1 - kR * k.kappa) * kR);  // sqrt(R' R)
    const double d = resting_overlap(k), d_ref = hertz(r_e), d_flat = hertz(kR);
    std::printf("%-26s overlap %.6e m, Hertz with R_e = %.4f R: %.6e (%+.3f %%); flat wall: %.6e (%+.2f %%)\n", k.name, d,
                r_e / kR, d_ref, 100 * (d / d_ref - 1), d_flat, 100 * (d_flat / d_ref - 1));
    EXPECT_NEAR(d / d_ref, 1.0, 0.005) << k.name;
    EXPECT_GT(std::fabs(d_flat / d_ref - 1), 0.03) << k.name << ": the case tells a curved wall from a flat one";
  }
}
