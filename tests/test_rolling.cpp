// Rolling resistance (dem/contact/rolling.hpp) against closed forms and
// rolling_resistance_single_sphere_flat_analytical.csv:
//   cdt, edem_standard, edem_rvd (constant torque, with a static branch): a
//        sphere rolling without slip on a flat wall decelerates at
//        (5/7) mu_r g (with its arm: R for cdt and edem_rvd against a wall, the
//        centre-to-contact distance for edem_standard); on a sub-critical
//        incline it holds still at any step, above it rolls at the closed form.
//   epsd (Ai et al. 2011 model C, elastic-plastic spring-dashpot): a sphere on an
//        incline stays at rest for tan(theta) < mu_r and rolls for tan(theta) > mu_r,
//        then (the spring fully mobilised) accelerating at
//        (5/7) g (sin(theta) - mu_r cos(theta)).
//   two spheres pressed together and spun separate the absolute rotation
//        (edem_standard) from the relative one (cdt, edem_rvd).
//   belt (a translating plane wall) sets a sphere rolling at 2/7 of its speed.
//
// Setup: glass-like sphere R = 10 mm on a rigid plane wall, E = 1e8 Pa (soft:
// the contact's vertical period is 3 ms, dt = 2e-5 s resolves it with ~150
// steps), sliding friction mu = 0.5 so it rolls without slip.  The sphere
// starts at its static overlap so there is no drop.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "app/scenario.hpp"
#include "verification_helpers.hpp"

using namespace augur;
using namespace augur::dem;
using namespace augur::dem::testing;

namespace {

constexpr double kR = 0.01, kRho = 2500, kE = 1e8, kNu = 0.3, kG = 9.81;

// Plane z = 0; gravity of magnitude g tilted by theta about y (down-slope +x).
Simulation make_sim(const std::string& rolling, double mu_r, double theta, const Vec3& v0, const Vec3& w0, double dt = 2e-5) {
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
  m.dt_s = dt;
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

// The arm of a sphere's contact with the plane: its centre-to-contact distance
// R - delta0 at the static overlap (EDEM standard's R_i), and the deceleration
// of a sphere rolling without slip against a rolling torque mu_r F_n L:
//   v = w g,  m a = F_t,  I dw/dt = -F_t g - mu_r F_n L   =>   a = mu_r g L g / (I/m + g^2)
// with g the centre-to-contact distance: (5/7) mu_r g for L = g = R.
// r_eff: the contact's R* (R on a flat wall; wall_contact_radius on a curved one)
double static_gap(double theta, double r_eff = kR) {
  Model m;
  m.materials.add(Material{"glass", kE, kNu, kRho});
  m.materials.add(rigid_material());
  const double E_star = m.materials.pair(0, 1).E_star, mass = sphere_mass(kRho, kR);
  return kR - std::pow(mass * kG * std::cos(theta) / (4.0 / 3.0 * E_star * std::sqrt(r_eff)), 2.0 / 3.0);
}
double rolling_deceleration(const std::string& law, double mu_r, double theta) {
  const double g = static_gap(theta), arm = law == "edem_standard" ? g : kR;  // cdt, edem_rvd: R* = R
  return mu_r * kG * std::cos(theta) * arm * g / (0.4 * kR * kR + g * g);
}

}  // namespace

// The three constant-torque laws (cdt, edem_standard, edem_rvd): deceleration
// against the closed form above, within 0.5 % (the issue's tolerance; the
// integration error is far smaller, the small vertical oscillation left from
// the start is damped by e = 0.5 within ~0.02 s, and the fit starts at
// 0.05 s), checked against the table's (5/7) mu_r g; the static branch does
// not touch a rolling sphere.
TEST(Rolling, ConstantTorqueFlatDeceleration) {
  const Csv csv = read_reference_csv("rolling_resistance_single_sphere_flat_analytical.csv");
  int checked = 0;
  for (const char* law : {"cdt", "edem_standard", "edem_rvd"})
    for (std::size_t row = 0; row < csv.rows.size(); ++row) {
      const double mu_r = csv.num(row, "mu_r (M_r = mu_r*R*Fn)"), v0 = csv.num(row, "v0_m_s");
      const double a_table = csv.num(row, "deceleration_m_s2"), t_stop = csv.num(row, "stop_time_s");
      // the table's closed form, recomputed (guards the reading of the table)
      ASSERT_NEAR(a_table, 5.0 / 7.0 * mu_r * kG, 1e-4);
      // a representative subset keeps the run short: mu_r 0.02 .. 0.3 at v0 = 0.5 m/s
      if (v0 != 0.5 || mu_r < 0.02) continue;
      const double a_ref = rolling_deceleration(law, mu_r, 0);
      EXPECT_NEAR(a_ref / a_table, 1.0, 1e-3) << "the arm R - delta0 differs from R by 4e-4 at most";
      Simulation s = make_sim(law, mu_r, 0, {v0, 0, 0}, {0, v0 / kR, 0});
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
      std::printf("%s mu_r %.2f: deceleration %.5f m/s^2 vs %.5f (err %+.3f %%), max slip velocity %.2e m/s\n",
                  law, mu_r, a, a_ref, 100 * (a / a_ref - 1), slip_max);
      EXPECT_NEAR(a / a_ref, 1.0, 0.005) << law << " mu_r " << mu_r;
      // rolling without slip: the contact point velocity stays ~0 (1 % of v0)
      EXPECT_LT(slip_max, 0.01 * v0) << "mu_r " << mu_r;
      ++checked;
    }
  EXPECT_GE(checked, 12);
}

// The static branch: a sphere set on an incline below the critical slope
// (tan(theta) = 0.05 and 0.08 < mu_r = 0.1) holds still with every
// constant-torque law, at every step: after 0.5 s its speed and its mean
// speed over the next 0.5 s are below 1e-9 m/s (the plain model A crept at a
// steady 5e-5 m/s, proportional to the step).  Above (tan = 0.2) it rolls at
//   a = g (sin(theta) g_c - mu_r cos(theta) L) g_c / (I/m + g_c^2)  ~  (5/7) g (sin - mu_r cos)
// within 0.5 %, at every step.
TEST(Rolling, ConstantTorqueHoldsOnSubcriticalIncline) {
  const double mu_r = 0.1;
  for (const char* law : {"cdt", "edem_standard", "edem_rvd"})
    for (const double dt : {2e-5, 1e-5, 5e-6}) {
      for (const double slope : {0.05, 0.08}) {
        Simulation s = make_sim(law, mu_r, std::atan(slope), {}, {}, dt);
        const std::int64_t half = static_cast<std::int64_t>(0.5 / dt);
        s.run(half);
        const double x0 = s.state().particles.x[0].x, v0 = norm(s.state().particles.v[0]);
        s.run(half);
        const double drift = std::fabs(s.state().particles.x[0].x - x0) / 0.5, v1 = norm(s.state().particles.v[0]);
        std::printf("%s dt %.0e tan %.2f: |v| %.2e, %.2e m/s, mean drift %.2e m/s\n", law, dt, slope, v0,
                    v1, drift);
        EXPECT_LT(v0, 1e-9) << law << " dt " << dt << " tan " << slope;
        EXPECT_LT(v1, 1e-9) << law << " dt " << dt << " tan " << slope;
        EXPECT_LT(drift, 1e-9) << law << " dt " << dt << " tan " << slope;
      }
      const double theta = std::atan(0.2);
      Simulation s = make_sim(law, mu_r, theta, {}, {}, dt);
      Fit fit;
      for (std::int64_t k = 1; k <= static_cast<std::int64_t>(0.5 / dt); ++k) {
        s.step();
        const double t = static_cast<double>(k) * dt;
        if (t > 0.1) fit.add(t, s.state().particles.v[0].x);
      }
      const double g = static_gap(theta), arm = std::string(law) == "edem_standard" ? g : kR;
      const double a_ref = kG * (std::sin(theta) * g - mu_r * std::cos(theta) * arm) * g / (0.4 * kR * kR + g * g);
      std::printf("%s dt %.0e tan 0.20: acceleration %.5f vs %.5f (err %+.3f %%)\n", law, dt, fit.slope(),
                  a_ref, 100 * (fit.slope() / a_ref - 1));
      EXPECT_NEAR(fit.slope() / a_ref, 1.0, 0.005) << law << " dt " << dt;
    }
}

// A packing stands still: two spheres side by side across a sub-critical
// incline (tan theta = 0.05, mu_r = 0.3) and a third in their groove, which
// runs down the slope.  No normal force holds the top sphere along the groove:
// the two contacts' friction does, and turns it, and for two equal spheres a
// contact's friction turns both alike, so the rate term of the static branch
// (which cancels only the relative rotation a contact's own friction gives)
// leaves that torque to be balanced by a creep w ~ torque mob dt / g.
// Without the held moment (kHoldStiffness = 0) the top sphere rolls down the
// groove at a speed proportional to the step (the heap of
// scenarios/lab/repose_heap.yaml crept at mm/s to cm/s and stood at 24-25 deg
// against EPSD's 30); with it every speed falls below 1e-9 m/s at each step.
// (edem_standard's rate term cancels each particle's own friction torque, so
// this stack holds it either way; its held moments keep the heap still.)
TEST(Rolling, ConstantTorqueStackHoldsOnSubcriticalIncline) {
  for (const char* law : {"cdt", "edem_rvd", "edem_standard"})
    for (const double dt : {2e-5, 1e-5}) {
      Simulation s = make_sim(law, 0.3, std::atan(0.05), {}, {}, dt);
      // the base spheres at their static overlap under 1.5 m g, the top one just above the groove
      const double mass = sphere_mass(kRho, kR), E_star = s.model().materials.pair(0, 1).E_star;
      const double d0 = std::pow(1.5 * mass * kG / (4.0 / 3.0 * E_star * std::sqrt(kR)), 2.0 / 3.0);
      s.mutable_state().particles.x[0] = {0, -kR, kR - d0};
      s.add_particle(0, kR, {0, kR, kR - d0}, {}, {});
      s.add_particle(0, kR, {0, 0, kR - d0 + std::sqrt(3.0) * kR + 1e-5}, {}, {});
      s.run(static_cast<std::int64_t>(0.5 / dt));  // settles (e = 0.5)
      double vmax = 0;
      const double x0 = s.state().particles.x[2].x;
      s.run(static_cast<std::int64_t>(0.5 / dt));
      for (int i = 0; i < 3; ++i) vmax = std::max(vmax, norm(s.state().particles.v[i]));
      const double drift = (s.state().particles.x[2].x - x0) / 0.5;
      std::printf("%s dt %.0e: stack max |v| %.2e m/s, top sphere's mean drift %.2e m/s\n", law, dt, vmax, drift);
      EXPECT_LT(vmax, 1e-9) << law << " dt " << dt;
      EXPECT_LT(std::fabs(drift), 1e-9) << law << " dt " << dt;
    }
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
  // (ConstantTorqueHoldsOnSubcriticalIncline holds it to 1e-9 m/s): < 1 % of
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

// EPSD's rest/roll threshold is tan(theta) = mu_r (the spring caps at
// mu_r R* F_n, R* = R against a wall): just below it (0.9 mu_r) the sphere
// holds (speed < 1e-4 m/s, displacement < 1 % of R after 1 s, as at
// tan = 0.05), just above (1.1 mu_r) it rolls with the fully mobilised
// resistance at (5/7) g (sin - mu_r cos) within 2 % (as at tan = 0.2):
// a threshold at mu_r/2 (R* taken as R/2) or at 2 mu_r would fail one of them.
TEST(Rolling, EpsdThresholdIsMuR) {
  const double mu_r = 0.1;
  {
    Simulation s = make_sim("epsd", mu_r, std::atan(0.9 * mu_r), {}, {});
    s.run(50000);
    const auto& P = s.state().particles;
    std::printf("epsd tan=0.9 mu_r: v %.3e m/s, displacement %.3e m\n", norm(P.v[0]), std::fabs(P.x[0].x));
    EXPECT_LT(norm(P.v[0]), 1e-4);
    EXPECT_LT(std::fabs(P.x[0].x), 0.01 * kR);
  }
  {
    const double theta = std::atan(1.1 * mu_r);
    Simulation s = make_sim("epsd", mu_r, theta, {}, {});
    const double dt = s.model().dt_s;
    Fit fit;
    for (std::int64_t k = 1; k <= 50000; ++k) {
      s.step();
      const double t = static_cast<double>(k) * dt;
      if (t > 0.3) fit.add(t, s.state().particles.v[0].x);
    }
    const double a_ref = 5.0 / 7.0 * kG * (std::sin(theta) - mu_r * std::cos(theta));
    std::printf("epsd tan=1.1 mu_r: acceleration %.5f vs %.5f (err %+.3f %%)\n", fit.slope(), a_ref,
                100 * (fit.slope() / a_ref - 1));
    EXPECT_NEAR(fit.slope() / a_ref, 1.0, 0.02);
  }
}

// Absolute against relative rotation: two equal spheres pressed together
// with F = 1 N between two frictionless walls (gravity off, mu = 0 between
// the spheres, mu_r = 0.1 between them only), spun about an axis across the
// line of centres.  Spin-down rate of each, I dw/dt = -T:
//   turning against each other (w_B = -w_A, rolling on each other):
//     cdt, edem_rvd     T = mu_r R* F = mu_r F R/2          (relative rotation 2 w, arm R*)
//     edem_standard     T = mu_r F R_i, R_i = R - delta/2    (each its own w, arm R_i: twice)
//   turning together (w_B = w_A, no relative rotation):
//     cdt, edem_rvd     T = 0
//     edem_standard     T = mu_r F R_i
// within 0.5 % (0 within 1e-6 of the standard law's rate).
TEST(Rolling, TwoSpheresSeparateAbsoluteFromRelativeRotation) {
  const double F = 1.0, mu_r = 0.1, w0 = 10.0, mass = sphere_mass(kRho, kR), I = 0.4 * mass * kR * kR;
  for (const char* law : {"cdt", "edem_rvd", "edem_standard"})
    for (const double sense : {-1.0, 1.0}) {
      Model m;
      Interaction pp, pw;
      pp.friction = 0;
      pp.rolling_friction = mu_r;
      pw.friction = 0;
      pw.rolling_friction = 0;
      m.materials.add(Material{"glass", kE, kNu, kRho}, pw);
      m.materials.add(rigid_material(), pw);
      m.materials.set_all_interactions(pw);
      m.materials.set_interaction(0, 0, pp);
      m.contact.rolling = law;
      m.gravity_m_s2 = {0, 0, 0};
      m.dt_s = 1e-5;
      m.max_radius_m = kR;
      m.domain.lo = {-1, -1, -1};
      m.domain.hi = {1, 1, 1};
      // static overlaps under F: sphere-sphere (R* = R/2) and sphere-wall (R* = R)
      const double dp = std::pow(F / (4.0 / 3.0 * m.materials.pair(0, 0).E_star * std::sqrt(kR / 2)), 2.0 / 3.0);
      const double dw = std::pow(F / (4.0 / 3.0 * m.materials.pair(0, 1).E_star * std::sqrt(kR)), 2.0 / 3.0);
      const double xw = 2 * kR - 0.5 * dp - dw;
      m.walls.push_back(Wall::plane("left", {-xw, 0, 0}, {1, 0, 0}, 1));
      m.walls.push_back(Wall::plane("right", {xw, 0, 0}, {-1, 0, 0}, 1));
      Simulation s(m, 1);
      s.add_particle(0, kR, {-(kR - 0.5 * dp), 0, 0}, {}, {0, w0, 0});
      s.add_particle(0, kR, {kR - 0.5 * dp, 0, 0}, {}, {0, sense * w0, 0});
      Fit fa, fb;
      for (int k = 1; k <= 300; ++k) {  // 3 ms: stopping takes >= 4 ms
        s.step();
        const auto& P = s.state().particles;
        const std::size_t a = P.id[0] == 0 ? 0 : 1;
        fa.add(k * m.dt_s, P.omega[a].y);
        fb.add(k * m.dt_s, P.omega[1 - a].y);
      }
      const double arm = kR - 0.5 * dp;
      const double T = std::string(law) == "edem_standard" ? mu_r * F * arm : (sense < 0 ? mu_r * F * kR / 2 : 0.0);
      const double T_std = mu_r * F * arm;
      std::printf("%s, %s: dw/dt %.3f, %.3f rad/s^2 vs %.3f\n", law, sense < 0 ? "against" : "together",
                  fa.slope(), fb.slope(), -T / I);
      EXPECT_NEAR(-fa.slope() * I, T, T > 0 ? 0.005 * T : 1e-6 * T_std) << law << " sense " << sense;
      // B turns the other way when counter-rotating: its rate has the opposite sign
      EXPECT_NEAR(-fb.slope() * I, sense * T, T > 0 ? 0.005 * T : 1e-6 * T_std) << law << " sense " << sense;
    }
}

// Whether the rolling moment acts back on the wall (the stated choice,
// ContactModelSpec::rolling_torque_on_walls): a sphere rolling on a fixed
// plane with cdt; the wall's torque about its point differs between the two
// settings by exactly the rolling moment mu_r R F_n, and the particle's
// motion not at all (same state hash).
TEST(Rolling, RollingTorqueOnWallsIsAStatedChoice) {
  const double mu_r = 0.05;
  Vec3 torque[2];
  std::uint64_t hash[2] = {};
  double f_n = 0;
  for (int on = 0; on < 2; ++on) {
    Model m;
    Interaction in;
    in.friction = 0.5;
    in.rolling_friction = mu_r;
    m.materials.add(Material{"glass", kE, kNu, kRho}, in);
    m.materials.add(rigid_material(), in);
    m.materials.set_all_interactions(in);
    m.contact.rolling = "cdt";
    m.contact.rolling_torque_on_walls = on == 1;
    m.gravity_m_s2 = {0, 0, -kG};
    m.dt_s = 2e-5;
    m.max_radius_m = kR;
    m.domain.lo = {-5, -1, -1};
    m.domain.hi = {20, 1, 1};
    m.walls.push_back(Wall::plane("floor", {0, 0, 0}, {0, 0, 1}, 1));
    Simulation s(m, 1);
    s.add_particle(0, kR, {0, 0, static_gap(0)}, {0.3, 0, 0}, {0, 0.3 / kR, 0});
    s.run(5000);
    torque[on] = s.report().wall_loads[0].torque_Nm;
    f_n = -s.report().wall_loads[0].force_N.z;
    hash[on] = s.state_hash();
  }
  EXPECT_EQ(hash[0], hash[1]) << "the particles' motion does not depend on it";
  // the sphere rolls along +x (w_y > 0): the moment on it is -y, its reaction on the floor +y
  EXPECT_NEAR(torque[1].y - torque[0].y, mu_r * kR * f_n, 1e-9 * mu_r * kR * f_n);
  EXPECT_NEAR(torque[1].x - torque[0].x, 0.0, 1e-12);
}

// A rotating wall's surface velocity, and every rolling law in a concave contact: a sphere
// (R = 10 mm) starts at rest at the bottom of a drum (radius R_d = 0.1 m, axis y) turning at
// w_d = 2 rad/s.  It slides until its contact point moves with the drum's surface, then rolls
// in place on it, carried up the rising side (-x) until gravity balances the friction, and
// rocks about that angle as a rolling pendulum (period 2 pi sqrt(7 (R_d - R) / (5 g)) = 0.71 s,
// swing +-7 deg, barely damped).  Over whole swings (between the first and the last upward
// crossing of the mean angle, 1-8 s) the sphere's tangential and spin equations average to
//   <F_t> = m g <sin theta>,   <F_t> g_c = mu_r L <F_n>,   <F_n> = m g <cos theta> + m <rho theta'^2>
//     =>  <sin theta> = mu_r (L / g_c) (<cos theta> + <rho theta'^2> / g)
// with g_c = R - delta the centre-to-contact distance, rho the centre's distance from the axis
// and L the law's arm (R* for cdt, edem_rvd and epsd: the concave contact's equivalent radius
// R / sqrt(1 - R/R_d) = 1.054 R, dem/walls.hpp wall_contact_radius; g_c for edem_standard); at
// rest tan(theta) = mu_r L / g_c, and the swing's centripetal load lifts the mean angle 0.6 %
// above it.  The mean spin is w_d R_d / g_c: the wall's surface velocity at the contact point
// (w_d R_d; taken at the centre's radius R_d - R it would be 10 % less).  Checked: the spin
// within 1e-4 (measured 1e-6), the balance within 1e-3 (measured -6e-5; an arm R/2 would be 50 %
// off), the mean angle within 1 % of the angle at rest, and theta = 0 without rolling
// resistance.  The relative rotation w_s - w_d and
// the sphere's own w_s point the same way here, so the four laws stand at the same angle.
TEST(Rolling, TurningDrumCarriesASphereToTanThetaEqualToMuR) {
  const double Rd = 0.1, wd = 2.0, mu_r = 0.1, dt = 2e-5;
  for (const char* law : {"none", "cdt", "edem_standard", "edem_rvd", "epsd"}) {
    const bool rolling = std::string(law) != "none";
    Model m;
    Interaction in;
    in.friction = 0.5;
    in.rolling_friction = rolling ? mu_r : 0.0;
    in.restitution = 0.5;
    m.materials.add(Material{"glass", kE, kNu, kRho}, in);
    m.materials.add(rigid_material(), in);
    m.materials.set_all_interactions(in);
    m.contact.rolling = law;
    m.gravity_m_s2 = {0, 0, -kG};
    m.dt_s = dt;
    m.max_radius_m = kR;
    m.domain.lo = {-0.15, -0.05, -0.15};
    m.domain.hi = {0.15, 0.05, 0.15};
    Wall drum = Wall::cylinder("drum", {0, 0, 0}, {0, 1, 0}, Rd, true, 1);
    drum.motion.kind = WallMotion::Kind::rotate;
    drum.motion.axis = {0, 1, 0};
    drum.motion.omega_rad_s = wd;
    m.walls.push_back(drum);
    // the drum's R* (Hertz's equivalent radius of the concave contact, dem/walls.hpp) and the
    // static gap under m g with it
    const double r_star = wall_contact_radius(kR, 1 / Rd);
    const double g_c = static_gap(0, r_star);
    Simulation s(m, 1);
    s.add_particle(0, kR, {0, 0, -(Rd - g_c)});
    s.run(static_cast<std::int64_t>(1.0 / dt));
    const std::int64_t n = static_cast<std::int64_t>(7.0 / dt);
    std::vector<double> th(static_cast<std::size_t>(n)), w(static_cast<std::size_t>(n)), rho(th.size());
    for (std::size_t k = 0; k < th.size(); ++k) {
      s.step();
      const auto& P = s.state().particles;
      th[k] = std::atan2(-P.x[0].x, -P.x[0].z);
      rho[k] = std::hypot(P.x[0].x, P.x[0].z);
      w[k] = P.omega[0].y;
    }
    // means over whole swings: between the first and the last upward crossing of the mean
    double theta = 0, spin = 0;
    std::size_t first = 0, last = th.size();
    for (int pass = 0; pass < 2; ++pass) {
      theta = spin = 0;
      for (std::size_t k = first; k < last; ++k) theta += th[k], spin += w[k];
      theta /= static_cast<double>(last - first);
      spin /= static_cast<double>(last - first);
      std::size_t f = 0, l = 0;
      for (std::size_t k = 1; k < th.size(); ++k)
        if (th[k - 1] < theta && th[k] >= theta) (f == 0 ? f : l) = k;
      ASSERT_GT(l, f + static_cast<std::size_t>(5.0 / dt)) << law << ": the swing spans the window";
      first = f, last = l;
    }
    const auto [lo, hi] = std::minmax_element(th.begin(), th.end());
    // the balance over whole swings: <sin> = mu_r (L / g_c) (<cos> + <rho theta'^2> / g), the normal
    // force with the swing's centripetal part (it makes theta's mean 0.5 % larger than at rest)
    double sin_m = 0, cos_m = 0, cen = 0;
    for (std::size_t k = first; k < last; ++k) {
      const double rate = (th[k] - th[k - 1]) / dt;
      sin_m += std::sin(th[k]), cos_m += std::cos(th[k]), cen += rho[k] * rate * rate;
    }
    const double nw = static_cast<double>(last - first);
    sin_m /= nw, cos_m /= nw, cen /= nw;
    const double L = std::string(law) == "edem_standard" ? g_c : r_star;  // the arm: R_i, or R* (cdt, rvd, epsd)
    const double balance = rolling ? mu_r * L / g_c * (cos_m + cen / kG) : 0.0;
    const double theta_ref = rolling ? std::atan(mu_r * L / g_c) : 0.0, spin_ref = wd * Rd / g_c;
    std::printf("drum, rolling %-13s: theta %.4f deg (at rest %.4f; swing %.2f to %.2f), <sin> %.6f (balance %.6f, "
                "%+.3f %%), spin %.4f rad/s (%.4f, %+.4f %%)\n",
                law, theta * 180 / std::numbers::pi, theta_ref * 180 / std::numbers::pi, *lo * 180 / std::numbers::pi,
                *hi * 180 / std::numbers::pi, sin_m, balance, rolling ? 100 * (sin_m / balance - 1) : 0.0, spin, spin_ref,
                100 * (spin / spin_ref - 1));
    EXPECT_NEAR(spin / spin_ref, 1.0, 1e-4) << law;
    if (rolling) {
      EXPECT_NEAR(sin_m / balance, 1.0, 1e-3) << law;
      EXPECT_NEAR(theta / theta_ref, 1.0, 0.01) << law << ": near the angle at rest";
    } else {
      EXPECT_NEAR(sin_m, 0.0, 1e-4);
    }
  }
}

// The laws by name in a scenario, the wall-torque choice, and the refusals:
// a rolling law without friction (a frictionless sphere slides instead of
// rolling), an unknown name (the message lists the valid ones), a choice that
// is not a boolean.  One message naming file, line, key, value and fix.
TEST(RollingLoader, LawsByNameTheWallChoiceAndTheRefusals) {
  const std::string base = R"(augur: 1
name: roll
time: {end_s: 0.01, rayleigh_fraction: 0.2}
contact: {rolling: edem_standard, rolling_torque_on_walls: false}
materials:
  - {name: grains, youngs_modulus_Pa: 5.0e6, poisson_ratio: 0.3, density_kg_m3: 1000}
interactions:
  default: {friction: 0.5, restitution: 0.5, rolling_friction: 0.1}
domain: {lo_m: [0, 0, 0], hi_m: [0.02, 0.02, 0.04]}
walls:
  - {name: box, type: box, material: grains, lo_m: [0, 0, 0], hi_m: [0.02, 0.02, 0.04]}
fill:
  - {name: bed, region: {box: {lo_m: [0, 0, 0], hi_m: [0.02, 0.02, 0.04]}}, count: 50, material: grains,
     size: {diameter_m: 0.002}}
)";
  const app::Scenario sc = app::parse_scenario(base, "roll.yaml");
  EXPECT_EQ(sc.model.contact.rolling, "edem_standard");
  EXPECT_FALSE(sc.model.contact.rolling_torque_on_walls);
  const auto edit = [&](const std::string& from, const std::string& to) {
    std::string text = base;
    return text.replace(text.find(from), from.size(), to);
  };
  EXPECT_TRUE(app::parse_scenario(edit(", rolling_torque_on_walls: false", ""), "roll.yaml").model.contact.rolling_torque_on_walls)
      << "the default keeps the reaction";
  const auto error_of = [&](const std::string& from, const std::string& to) {
    try {
      app::parse_scenario(edit(from, to), "roll.yaml");
    } catch (const app::ScenarioError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  const std::string frictionless = error_of("rolling: edem_standard,", "rolling: edem_rvd, tangential: none,");
  EXPECT_NE(frictionless.find("roll.yaml:4: contact.rolling: 'edem_rvd'; expected rolling: none with tangential: none"),
            std::string::npos)
      << frictionless;
  EXPECT_NE(frictionless.find("needs tangential friction; it takes tangential: mindlin"), std::string::npos) << frictionless;
  const std::string unknown = error_of("rolling: edem_standard,", "rolling: edem,");
  EXPECT_NE(unknown.find("contact.rolling: 'edem'"), std::string::npos) << unknown;
  EXPECT_NE(unknown.find("edem_standard"), std::string::npos) << unknown;
  const std::string flag = error_of("rolling_torque_on_walls: false", "rolling_torque_on_walls: 2");
  EXPECT_NE(flag.find("contact.rolling_torque_on_walls: '2'"), std::string::npos) << flag;
}
