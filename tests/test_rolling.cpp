// Rolling resistance, after Ai, Chen, Rotter & Ooi, Powder Technology 206
// (2011) 269-282, against rolling_resistance_single_sphere_flat_analytical.csv.
//
//   cdt  (model A, constant directional torque M_r = mu_r R* F_n): a sphere
//        rolling without slip on a flat wall decelerates at (5/7) mu_r g.
//   epsd (model C, elastic-plastic spring-dashpot): a sphere on an incline
//        stays at rest for tan(theta) < mu_r and rolls for tan(theta) > mu_r,
//        then (the spring fully mobilised) accelerating at
//        (5/7) g (sin(theta) - mu_r cos(theta)).
//   belt (a translating plane wall) sets a sphere rolling at 2/7 of its speed.
//
// Setup: glass-like sphere R = 10 mm on a rigid plane wall, E = 1e8 Pa (soft:
// the contact's vertical period is 3 ms, dt = 2e-5 s resolves it with ~150
// steps), sliding friction mu = 0.5 so it rolls without slip.  The sphere
// starts at its static overlap so there is no drop.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>

#include "verification_helpers.hpp"

using namespace augur;
using namespace augur::dem;
using namespace augur::dem::testing;

namespace {

constexpr double kR = 0.01, kRho = 2500, kE = 1e8, kNu = 0.3, kG = 9.81;

// Plane z = 0; gravity of magnitude g tilted by theta about y (down-slope +x).
Simulation make_sim(const std::string& rolling, double mu_r, double theta, const Vec3& v0, const Vec3& w0) {
  Model m;
  Interaction in;
  in.friction = 0.5;
  in.rolling_friction = mu_r;
  in.restitution = 0.5;
  m.materials.add(Material{"glass", kE, kNu, kRho}, in);
  m.materials.add(rigid_material(), in);
  m.materials.set_all_interactions(in);
  m.contact.rolling = rolling;
  m.gravity_m_s2 = {kG * std::sin(theta), 0, -kG * std::cos(theta)};
  m.dt_s = 2e-5;
  m.max_radius_m = kR;
  m.domain.lo = {-5, -1, -1};
  m.domain.hi = {20, 1, 1};
  m.walls.push_back(Wall::plane("floor", {0, 0, 0}, {0, 0, 1}, 1));
  // static overlap under the normal load m g cos(theta)
  const double mass = sphere_mass(kRho, kR);
  const double E_star = m.materials.pair(0, 1).E_star;
  const double delta0 = std::pow(mass * kG * std::cos(theta) / (4.0 / 3.0 * E_star * std::sqrt(kR)), 2.0 / 3.0);
  Simulation s(m, 1);
  s.add_particle(0, kR, {0, 0, kR - delta0}, v0, w0);
  return s;
}

// least-squares slope of v(t)
struct Fit {
  double n = 0, st = 0, sv = 0, stt = 0, stv = 0;
  void add(double t, double v) {
    n += 1;
    st += t;
    sv += v;
    stt += t * t;
    stv += t * v;
  }
  double slope() const { return (n * stv - st * sv) / (n * stt - st * st); }
};

}  // namespace

// CDT: deceleration (5/7) mu_r g within 2 % (the brief's tolerance; the
// integration error is far smaller, the small vertical oscillation left from
// the start is damped by e = 0.5 within ~0.02 s, and the fit starts at 0.05 s).
TEST(Rolling, CdtFlatDecelerationIsFiveSeventhsMuRG) {
  const Csv csv = read_reference_csv("rolling_resistance_single_sphere_flat_analytical.csv");
  int checked = 0;
  for (std::size_t row = 0; row < csv.rows.size(); ++row) {
    const double mu_r = csv.num(row, "mu_r (M_r = mu_r*R*Fn)"), v0 = csv.num(row, "v0_m_s");
    const double a_ref = csv.num(row, "deceleration_m_s2"), t_stop = csv.num(row, "stop_time_s");
    // the table's closed form, recomputed (guards the reading of the table)
    ASSERT_NEAR(a_ref, 5.0 / 7.0 * mu_r * kG, 1e-4);
    // a representative subset keeps the run short: mu_r 0.02 .. 0.3 at v0 = 0.5 m/s
    if (v0 != 0.5 || mu_r < 0.02) continue;
    Simulation s = make_sim("cdt", mu_r, 0, {v0, 0, 0}, {0, v0 / kR, 0});
    const double dt = s.model().dt_s;
    Fit fit;
    const std::int64_t steps = static_cast<std::int64_t>(0.8 * t_stop / dt);
    double slip_max = 0;
    for (std::int64_t k = 1; k <= steps; ++k) {
      s.step();
      const double t = static_cast<double>(k) * dt;
      const auto& P = s.state().particles;
      if (t > 0.05) fit.add(t, P.v[0].x);
      slip_max = std::max(slip_max, std::fabs(P.v[0].x - kR * P.omega[0].y));
    }
    const double a = -fit.slope();
    std::printf("cdt mu_r %.2f: deceleration %.5f m/s^2 vs %.5f (err %+.3f %%), max slip velocity %.2e m/s\n", mu_r, a,
                a_ref, 100 * (a / a_ref - 1), slip_max);
    EXPECT_NEAR(a / a_ref, 1.0, 0.02) << "mu_r " << mu_r;
    // rolling without slip: the contact point velocity stays ~0 (1 % of v0)
    EXPECT_LT(slip_max, 0.01 * v0) << "mu_r " << mu_r;
    ++checked;
  }
  EXPECT_GE(checked, 4);
}

// Without rolling resistance the same sphere keeps rolling (guards against a
// deceleration that is not from the rolling law): < 0.5 % of the cdt value at mu_r = 0.02.
TEST(Rolling, NoRollingLawNoDeceleration) {
  Simulation s = make_sim("none", 0.02, 0, {0.5, 0, 0}, {0, 0.5 / kR, 0});
  const double dt = s.model().dt_s;
  Fit fit;
  for (std::int64_t k = 1; k <= 25000; ++k) {
    s.step();
    const double t = static_cast<double>(k) * dt;
    if (t > 0.05) fit.add(t, s.state().particles.v[0].x);
  }
  EXPECT_LT(std::fabs(fit.slope()), 0.005 * 5.0 / 7.0 * 0.02 * kG);
}

// EPSD on an incline (gravity tilted): mu_r = 0.1.
//   tan(theta) = 0.05: at rest after 1 s (speed below 1e-4 m/s, displacement
//   below 1 % of R: the rolling spring's compliance allows ~5e-6 m);
//   tan(theta) = 0.2: rolls, with the fully mobilised resistance, at
//   (5/7) g (sin - mu_r cos) within 2 % (as for cdt).
TEST(Rolling, EpsdIncline) {
  const double mu_r = 0.1;
  {
    const double theta = std::atan(0.05);
    Simulation s = make_sim("epsd", mu_r, theta, {}, {});
    s.run(50000);  // 1 s
    const auto& P = s.state().particles;
    std::printf("epsd tan=0.05: v %.3e m/s, displacement %.3e m\n", norm(P.v[0]), std::fabs(P.x[0].x));
    EXPECT_LT(norm(P.v[0]), 1e-4);
    EXPECT_LT(std::fabs(P.x[0].x), 0.01 * kR);
  }
  {
    const double theta = std::atan(0.2);
    Simulation s = make_sim("epsd", mu_r, theta, {}, {});
    const double dt = s.model().dt_s;
    Fit fit;
    for (std::int64_t k = 1; k <= 25000; ++k) {
      s.step();
      const double t = static_cast<double>(k) * dt;
      if (t > 0.1) fit.add(t, s.state().particles.v[0].x);
    }
    const double a = fit.slope(), a_ref = 5.0 / 7.0 * kG * (std::sin(theta) - mu_r * std::cos(theta));
    std::printf("epsd tan=0.2: acceleration %.5f vs %.5f (err %+.3f %%), displacement %.3f m\n", a, a_ref,
                100 * (a / a_ref - 1), s.state().particles.x[0].x);
    EXPECT_NEAR(a / a_ref, 1.0, 0.02);
  }
  // and cdt with the same incline below mu_r must not roll downhill either
  // (its torque opposes the spin; the sphere chatters about rest): < 1 % of
  // the rolling case's 0.5 s speed
  {
    const double theta = std::atan(0.05);
    Simulation s = make_sim("cdt", mu_r, theta, {}, {});
    s.run(25000);
    EXPECT_LT(std::fabs(s.state().particles.v[0].x), 0.01 * 5.0 / 7.0 * kG * 0.1 * 0.5);
  }
}

// A moving wall drives rolling through friction: a sphere set down at rest on
// a belt (plane wall translating at V along x) slides until its contact point
// moves with the belt, then rolls with v = (2/7) V, w_y = -(5/7) V / R (impulse
// balance about the contact point).  0.5 % on v (the residual vertical
// oscillation of the soft contact after 1 s is ~1e-4) and on the contact-point
// speed.
TEST(Rolling, BeltWallDrivesRollingAtTwoSeventhsOfItsSpeed) {
  Model m;
  Interaction in;
  in.friction = 0.5;
  in.restitution = 0.5;
  m.materials.add(Material{"glass", kE, kNu, kRho}, in);
  m.materials.set_all_interactions(in);
  m.gravity_m_s2 = {0, 0, -kG};
  m.dt_s = 2e-5;
  m.max_radius_m = kR;
  m.domain.lo = {-5, -1, -1};
  m.domain.hi = {5, 1, 1};
  const double V = 0.7;
  Wall belt = Wall::plane("belt", {0, 0, 0}, {0, 0, 1}, 0);
  belt.motion.kind = WallMotion::Kind::translate;
  belt.motion.velocity_m_s = {V, 0, 0};
  m.walls.push_back(belt);
  Simulation s(m, 1);
  const double E_star = m.materials.pair(0, 0).E_star;
  const double delta0 = std::pow(sphere_mass(kRho, kR) * kG / (4.0 / 3.0 * E_star * std::sqrt(kR)), 2.0 / 3.0);
  s.add_particle(0, kR, {0, 0, kR - delta0});
  s.run(50000);  // 1 s; the slip phase lasts (2/7) V / (mu g) = 0.04 s
  const auto& P = s.state().particles;
  std::printf("belt: v %.5f (2/7 V = %.5f), contact point %.5f (V = %.2f)\n", P.v[0].x, 2.0 / 7.0 * V,
              P.v[0].x - kR * P.omega[0].y, V);
  EXPECT_NEAR(P.v[0].x / (2.0 / 7.0 * V), 1.0, 0.005);
  EXPECT_NEAR((P.v[0].x - kR * P.omega[0].y) / V, 1.0, 0.005);
  EXPECT_NEAR(s.report().wall_loads[0].force_N.z / (-sphere_mass(kRho, kR) * kG), 1.0, 0.005);
}
