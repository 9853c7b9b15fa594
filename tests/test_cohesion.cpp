// The cohesion pieces (dem/contact/cohesion.hpp): JKR pull-off and the JKR
// force-overlap relation, through the piece and through the engine (pairs of
// equal and unequal spheres, a plane and a triangulated plane, contacts held
// in tension across list rebuilds); SJKR's force against the overlap circle;
// the energy tally with cohesion; `none` bitwise the law it was; the loader's
// keys.
#include <gtest/gtest.h>

#include <unistd.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <memory>
#include <numbers>
#include <regex>
#include <string>
#include <string_view>
#include <vector>

#include "app/checkpoint.hpp"
#include "app/scenario.hpp"
#include "dem/contact/law.hpp"
#include "dem/contact/registry.hpp"
#include "dem/simulation.hpp"
#include "dem/state_visit.hpp"
#include "dem/trimesh.hpp"
#include "verification_helpers.hpp"

using namespace augur;
using namespace augur::dem;
using namespace augur::dem::testing;

namespace {

constexpr double kPi = std::numbers::pi;

// ---------------------------------------------------------------- JKR theory, independent of the piece --
// delta(a) = a^2/R - sqrt(2 pi gamma a / E), F(a) = 4 E a^3 / (3 R) - sqrt(8 pi gamma E a^3)
struct Jkr {
  double E, R, gamma;
  double delta(double a) const { return a * a / R - std::sqrt(2 * kPi * gamma * a / E); }
  double force(double a) const { return 4 * E * a * a * a / (3 * R) - std::sqrt(8 * kPi * gamma * E * a * a * a); }
  double a_break() const { return std::cbrt(kPi * gamma * R * R / (8 * E)); }  // d delta / da = 0
  double delta_break() const { return -0.75 * std::cbrt(kPi * kPi * gamma * gamma * R / (E * E)); }
  double pull_off() const { return 1.5 * kPi * gamma * R; }
  // the stable branch a >= a_break by bisection (delta(a) increases there)
  double radius(double d) const {
    double lo = a_break(), hi = lo;
    while (delta(hi) < d) hi *= 2;
    for (int k = 0; k < 200; ++k) {
      const double mid = 0.5 * (lo + hi);
      (delta(mid) < d ? lo : hi) = mid;
    }
    return 0.5 * (lo + hi);
  }
  // energy lost over a cycle: -int_{delta_c}^{0} F d delta along the branch (Simpson in a)
  double hysteresis() const {
    const double a0 = radius(0.0), ac = a_break();
    const int n = 20000;
    const double h = (a0 - ac) / n;
    auto g = [&](double a) { return force(a) * (2 * a / R - 0.5 * std::sqrt(2 * kPi * gamma / (E * a))); };  // F d delta/da
    double s = g(ac) + g(a0);
    for (int k = 1; k < n; ++k) s += (k % 2 ? 4 : 2) * g(ac + k * h);
    return -s * h / 3;
  }
};

Material glass() { return Material{"glass", 5e6, 0.3, 2500}; }

PairCoeffs pair_coeffs(const Interaction& in) {
  MaterialTable t;
  t.add(glass(), in);
  return t.pair(0, 0);
}

// the JKR piece's normal force at overlap delta, effective radius R*
double jkr_piece_force(const PairCoeffs& c, double r_eff, double delta) {
  ContactKinematics k;
  k.r_eff = r_eff;
  k.delta = delta;
  double hist = 1.0;  // in contact
  return JkrCohesion::normal<HertzNormal>(c, k, 0.0, &hist).no.f_el;
}

}  // namespace

// The piece at the points of the JKR curve: a from a_break (the fold) to 20 a0,
// delta(a) from the relation, the force against F(a).  The closed form is exact
// up to rounding; at the fold a(delta) is a square root (da/ddelta infinite),
// where any method loses half the digits of delta: 1e-7 F_c.  At sigma^3 = 3/4
// (a = a0 (3/4)^(2/3)) the force is the pull-off -3/2 pi gamma R*, the least
// over the branch.
TEST(JkrPiece, ForceOverlapCurveMatchesJkrTheory) {
  Interaction in;
  in.surface_energy_J_m2 = 0.5;
  const PairCoeffs c = pair_coeffs(in);
  for (const double r_eff : {0.5e-3, 0.75e-3, 1e-3}) {
    const Jkr th{c.E_star, r_eff, 0.5};
    const double a0 = th.radius(0.0), fc = th.pull_off();
    EXPECT_NEAR(a0, std::cbrt(2 * kPi * 0.5 * r_eff * r_eff / c.E_star), 1e-12 * a0);
    for (const double x : {1.0 + 1e-9, 1.01, 1.2, 1.5, 2.0, 2.52, 3.0, 5.0, 10.0, 50.0}) {
      const double a = x * th.a_break();
      const double f = jkr_piece_force(c, r_eff, th.delta(a));
      EXPECT_NEAR(f, th.force(a), 1e-7 * fc + 1e-12 * std::fabs(th.force(a))) << "R* " << r_eff << " a/a_c " << x;
    }
    const double a_pull = a0 * std::pow(0.75, 2.0 / 3.0);
    EXPECT_NEAR(jkr_piece_force(c, r_eff, th.delta(a_pull)), -fc, 1e-12 * fc);
    // the least force over the branch, on a fine grid of overlaps
    double least = 0;
    for (int k = 0; k <= 20000; ++k) {
      const double d = th.delta_break() + (0.0 - th.delta_break()) * k / 20000.0;
      least = std::min(least, jkr_piece_force(c, r_eff, d));
    }
    EXPECT_NEAR(least, -fc, 1e-6 * fc);
    // the reach the lists use is the break distance
    EXPECT_NEAR(JkrCohesion::reach(c, r_eff), -th.delta_break(), 1e-12 * -th.delta_break());
  }
  // no adhesion: Hertz (a^3/R* for a delta, rounding)
  const PairCoeffs h = pair_coeffs(Interaction{});
  for (const double d : {1e-7, 1e-5, 1e-4}) {
    const double hertz = HertzNormal::eval(h, 1e-3, d).f_el;
    EXPECT_NEAR(jkr_piece_force(h, 1e-3, d), hertz, 1e-14 * hertz) << d;
  }
}

namespace {

enum class Partner { sphere, plane, mesh };

struct Pulled {
  std::vector<double> delta, f_n;  // every step while in contact
  double delta_first_apart = 0;    // the first overlap found without a contact
  std::int64_t rebuilds = 0;
};

// Pulls particle 1 (radius r1) straight off its partner (a sphere of radius r2,
// the plane z = 0, or the same plane as two triangles) at `speed`, starting at
// overlap delta0: before each step the velocities are set so that after the
// opening half kick the particles move at exactly +-speed/2 (or speed against
// a wall).  Records the normal force on particle 1 against the overlap.
Pulled pull_apart(Partner partner, double r1, double r2, double gamma, double delta0, double delta_end, double speed,
                  double skin) {
  Model m;
  Interaction in;
  in.friction = 0.5;
  in.surface_energy_J_m2 = gamma;
  m.materials.add(glass(), in);
  m.contact.damping = "none";  // the elastic JKR force alone
  m.contact.cohesion = "jkr";
  m.gravity_m_s2 = {0, 0, 0};
  m.domain.lo = {-0.02, -0.02, -0.02};
  m.domain.hi = {0.02, 0.02, 0.02};
  m.dt_s = 1e-6;
  m.skin_m = skin;
  m.max_radius_m = std::max(r1, r2);
  if (partner == Partner::plane) m.walls.push_back(Wall::plane("floor", {0, 0, 0}, {0, 0, 1}, 0));
  if (partner == Partner::mesh) {
    std::vector<Vec3> v{{-0.01, -0.01, 0}, {0.01, -0.01, 0}, {0.01, 0.01, 0}, {-0.01, 0.01, 0}};
    std::vector<std::array<int, 3>> t{{0, 1, 2}, {0, 2, 3}};
    m.walls.push_back(Wall::from_mesh("floor", std::make_shared<TriMesh>(std::move(v), std::move(t)), 0));
  }
  Simulation s(m, 1);
  const Vec3 axis = partner == Partner::sphere ? Vec3{1, 0, 0} : Vec3{0, 0, 1};
  if (partner == Partner::sphere) {
    s.add_particle(0, r1, {-r1 + 0.5 * delta0, 0, 0});
    s.add_particle(0, r2, {r2 - 0.5 * delta0, 0, 0});
  } else {
    s.add_particle(0, r1, {0.003, -0.002, r1 - delta0});  // inside one of the mesh's triangles
  }
  s.refresh_forces();
  const double h = 0.5 * m.dt_s;
  Pulled out;
  auto& P = s.mutable_state().particles;
  for (int step = 0; step < 10000000; ++step) {
    const std::size_t i = index_of(s, 0);
    if (partner == Partner::sphere) {
      const std::size_t j = index_of(s, 1);
      P.v[i] = -0.5 * speed * axis - h * P.inv_mass[i] * P.f[i];
      P.v[j] = 0.5 * speed * axis - h * P.inv_mass[j] * P.f[j];
      P.omega[i] = P.omega[j] = {};
    } else {
      P.v[i] = speed * axis - h * P.inv_mass[i] * P.f[i];
      P.omega[i] = {};
    }
    s.step();
    const std::size_t a = index_of(s, 0);
    double delta;
    if (partner == Partner::sphere) {
      const std::size_t b = index_of(s, 1);
      delta = r1 + r2 - norm(P.x[b] - P.x[a]);
    } else {
      delta = r1 - P.x[a].z;
    }
    const std::int64_t contacts = partner == Partner::sphere ? s.report().pair_contacts : s.report().wall_contacts;
    const double f = dot(P.f[a], partner == Partner::sphere ? -1.0 * axis : axis);  // along n (partner -> particle 1)
    if (contacts == 0 || f == 0.0) {  // (the step that breaks the contact reports it without force)
      if (out.delta_first_apart == 0) out.delta_first_apart = delta;
    } else {
      EXPECT_EQ(out.delta_first_apart, 0) << "a contact came back after it broke";
      out.delta.push_back(delta);
      out.f_n.push_back(f);
    }
    if (delta < delta_end) break;
  }
  out.rebuilds = s.state().list_builds;
  return out;
}

}  // namespace

// Two spheres (equal and unequal radii), a sphere and a plane (R* = R), a
// sphere and a triangulated plane, pulled apart at 1 mm/s from a compressed
// contact (1e-9 m per step) through the pull-off to beyond the break.  The
// skin (2 um) is half the break distance, so the lists are rebuilt while the
// contact holds in tension: the candidates' cut-off must cover delta_c.
//   - every sample lies on the JKR curve: 1e-6 F_c (the fold's square root,
//     see the piece test, and the samples' overlap from positions ~1e-2 m
//     across, 1e-18 m of rounding in delta: 1e-9 F_c there)
//   - the largest tension is the pull-off 3/2 pi gamma R*: the force is flat at
//     its extreme, so a grid of 1e-9 m (1e-4 of delta_c) misses it by
//     ~(1e-4)^2: 1e-6
//   - the contact holds down to delta_c and breaks within the step after it
TEST(JkrPullOff, PairsPlaneAndMeshPullOffAtOneAndAHalfPiGammaR) {
  const double gamma = 0.5, speed = 1e-3;
  struct Case {
    const char* what;
    Partner partner;
    double r1, r2;
  };
  for (const Case& k : {Case{"equal spheres", Partner::sphere, 1e-3, 1e-3}, Case{"unequal spheres", Partner::sphere, 1e-3, 3e-3},
                        Case{"sphere on a plane", Partner::plane, 1e-3, 0}, Case{"sphere on a mesh plane", Partner::mesh, 1e-3, 0}}) {
    const double r_eff = k.partner == Partner::sphere ? k.r1 * k.r2 / (k.r1 + k.r2) : k.r1;
    const PairCoeffs c = pair_coeffs(Interaction{});
    const Jkr th{c.E_star, r_eff, gamma};
    const double dc = th.delta_break();
    const Pulled p = pull_apart(k.partner, k.r1, k.r2, gamma, -2 * dc, 1.2 * dc, speed, 2e-6);
    ASSERT_GT(p.delta.size(), 1000u) << k.what;
    double least = 0, worst = 0;
    for (std::size_t q = 0; q < p.delta.size(); ++q) {
      least = std::min(least, p.f_n[q]);
      worst = std::max(worst, std::fabs(p.f_n[q] - th.force(th.radius(p.delta[q]))));
    }
    EXPECT_LT(worst, 1e-6 * th.pull_off()) << k.what;
    EXPECT_NEAR(-least, th.pull_off(), 1e-6 * th.pull_off()) << k.what;
    const double last = p.delta.back();
    EXPECT_GE(last, dc) << k.what << ": held beyond the break";
    EXPECT_LT(last - dc, 2 * speed * 1e-6) << k.what << ": broke early (at " << last << ", delta_c " << dc << ")";
    EXPECT_LT(p.delta_first_apart, dc) << k.what;
    EXPECT_GT(p.rebuilds, 3) << k.what << ": the lists were rebuilt while the contact held";
    std::printf("%s: R* %.2e m, pull-off %.6e N (theory %.6e), curve within %.1e N, held to %.4e m (delta_c %.4e), %lld builds\n",
                k.what, r_eff, -least, th.pull_off(), worst, last, dc, static_cast<long long>(p.rebuilds));
  }
}

// SJKR: at a few overlaps, two spheres (and a sphere on a plane) at rest feel
// the Hertz force less k_c pi a^2, a the radius of the circle where the two
// surfaces cross (from the geometry of the two spheres: a^2 = R1^2 - x^2,
// x = (d^2 + R1^2 - R2^2) / (2 d); on a plane a^2 = R^2 - (R - delta)^2).
// Through the engine (refresh_forces, the force on the particle); rounding only: 1e-12.
TEST(SjkrPiece, ForceIsEnergyDensityTimesOverlapCircleArea) {
  const double kc = 2e4;
  for (const double r2 : {1e-3, 2.5e-3, 0.0}) {  // 0: the plane
    for (const double delta : {1e-6, 1e-5, 1e-4, 3e-4}) {
      Model m;
      Interaction in;
      in.cohesion_energy_density_J_m3 = kc;
      m.materials.add(glass(), in);
      m.contact.cohesion = "sjkr";
      m.gravity_m_s2 = {0, 0, 0};
      m.domain.lo = {-0.02, -0.02, -0.02};
      m.domain.hi = {0.02, 0.02, 0.02};
      m.max_radius_m = 2.5e-3;
      const double r1 = 1e-3;
      if (r2 == 0) m.walls.push_back(Wall::plane("floor", {0, 0, 0}, {0, 0, 1}, 0));
      Simulation s(m, 1);
      double a2, r_eff;
      if (r2 > 0) {
        const double d = r1 + r2 - delta;
        s.add_particle(0, r1, {0, 0, 0});
        s.add_particle(0, r2, {d, 0, 0});
        const double x = (d * d + r1 * r1 - r2 * r2) / (2 * d);
        a2 = r1 * r1 - x * x;
        r_eff = r1 * r2 / (r1 + r2);
      } else {
        s.add_particle(0, r1, {0, 0, r1 - delta});
        a2 = r1 * r1 - (r1 - delta) * (r1 - delta);
        r_eff = r1;
      }
      s.refresh_forces();
      const auto& P = s.state().particles;
      const std::size_t i = index_of(s, 0);
      const double f_n = r2 > 0 ? -P.f[i].x : P.f[i].z;
      const double hertz = 4.0 / 3.0 * m.materials.pair(0, 0).E_star * std::sqrt(r_eff) * std::pow(delta, 1.5);
      const double expect = hertz - kc * kPi * a2;
      EXPECT_NEAR(f_n, expect, 1e-12 * (hertz + kc * kPi * a2)) << "R2 " << r2 << " delta " << delta;
      if (delta <= 0.01 * r1) {  // (delta/R corrections of order 1 %)
        EXPECT_NEAR(a2, 2 * r_eff * delta, 0.01 * a2) << "a^2 ~ 2 R* delta for small overlaps: " << r2 << " " << delta;
      }
    }
  }
}

// SJKR's potential (in the elastic energy) is the integral of its force: the
// energy kernel's U(delta) differentiated numerically gives the force (central
// differences, h = 1e-4 delta: truncation ~1e-8 relative).
TEST(SjkrPiece, EnergyIsTheIntegralOfTheForce) {
  Interaction in;
  in.cohesion_energy_density_J_m3 = 2e4;
  const PairCoeffs c = pair_coeffs(in);
  for (const double r2 : {1e-3, 3e-3, 0.0}) {
    const double r1 = 1e-3, r_eff = r2 > 0 ? r1 * r2 / (r1 + r2) : r1, u = r2 > 0 ? 1 / (r1 + r2) : 0.0;
    for (const double delta : {1e-5, 1e-4, 5e-4}) {
      ContactKinematics k;
      k.r_eff = r_eff;
      k.inv_r_sum = u;
      k.delta = delta;
      const double f = SjkrCohesion::normal<HertzNormal>(c, k, 0, nullptr).no.f_el;
      const double hd = 1e-4 * delta;
      const double dU = (SjkrCohesion::energy<HertzNormal>(c, r_eff, u, delta + hd) -
                         SjkrCohesion::energy<HertzNormal>(c, r_eff, u, delta - hd)) / (2 * hd);
      EXPECT_NEAR(dU, f, 1e-6 * std::fabs(f) + 1e-9 * HertzNormal::eval(c, r_eff, delta).f_el) << r2 << " " << delta;
    }
  }
  // JKR's too, along the branch
  in.surface_energy_J_m2 = 0.5;
  const PairCoeffs j = pair_coeffs(in);
  const Jkr th{j.E_star, 5e-4, 0.5};
  for (const double x : {1.05, 1.5, 3.0, 10.0}) {
    const double delta = th.delta(x * th.a_break()), hd = 1e-5 * std::fabs(th.delta_break());
    const double dU = (JkrCohesion::energy<HertzNormal>(j, 5e-4, 0, delta + hd) - JkrCohesion::energy<HertzNormal>(j, 5e-4, 0, delta - hd)) /
                      (2 * hd);
    EXPECT_NEAR(dU, jkr_piece_force(j, 5e-4, delta), 1e-5 * th.pull_off()) << x;
  }
  EXPECT_NEAR(JkrCohesion::energy<HertzNormal>(j, 5e-4, 0, 0.0), 0.0, 1e-12 * th.pull_off() * std::fabs(th.delta_break()))
      << "U = 0 at touch";
}

// Two elastic spheres (no damping) meet head-on at 0.2 m/s and part: JKR takes
// the hysteresis of its cycle, W = -int_{delta_c}^0 F d(delta) (0.663 pi gamma
// a0^2, here 4 % of the kinetic energy), from the kinetic energy; the tally
// counts it as normal dissipation.
//   - KE lost = W within 3 %: the force jumps at touch (to -4/3 pi gamma R*)
//     and at the break (from -5/6 pi gamma R*) within a step, a step's work
//     F_c v dt ~ 1 % of W each
//   - tally = KE lost within 1e-3 W: the tally counts the jumps' step errors
//     (cohesion.hpp); what is left is the smooth part's O(dt^2) and the
//     jumps' second-order terms
TEST(JkrEnergy, ElasticImpactLosesTheHysteresis) {
  const double gamma = 0.5, R = 1e-3, v = 0.2;
  Model m;
  Interaction in;
  in.surface_energy_J_m2 = gamma;
  m.materials.add(glass(), in);
  m.contact.damping = "none";
  m.contact.cohesion = "jkr";
  const PairCoeffs& c = m.materials.pair(0, 0);
  const double mass = sphere_mass(2500, R);
  const HertzImpact hi = hertz_impact(c.E_star, R / 2, mass / 2, v);
  m.dt_s = hi.t_c / 2000;
  m.gravity_m_s2 = {0, 0, 0};
  m.max_radius_m = R;
  m.domain.lo = {-0.05, -0.05, -0.05};
  m.domain.hi = {0.05, 0.05, 0.05};
  m.energy_tally = true;
  Simulation s(m, 1);
  s.add_particle(0, R, {-R - 3 * v * m.dt_s, 0, 0}, {0.5 * v, 0, 0});
  s.add_particle(0, R, {R + 3 * v * m.dt_s, 0, 0}, {-0.5 * v, 0, 0});
  const auto kinetic = [&] { return s.energies().kinetic_translational_J + s.energies().kinetic_rotational_J; };
  const double ke0 = kinetic();
  bool touched = false;
  for (int k = 0; k < 100000; ++k) {
    s.step();
    if (s.report().pair_contacts > 0) touched = true;
    else if (touched) break;
  }
  ASSERT_TRUE(touched);
  ASSERT_EQ(s.report().pair_contacts, 0) << "parted";
  const double lost = ke0 - kinetic();
  const double W = Jkr{c.E_star, R / 2, gamma}.hysteresis();
  const double a0 = std::cbrt(2 * kPi * gamma * R * R / 4 / c.E_star);
  EXPECT_NEAR(W, 0.662996 * kPi * gamma * a0 * a0, 1e-5 * W) << "the hysteresis in closed form (cohesion.hpp)";
  EXPECT_NEAR(lost, W, 0.03 * W);
  const EnergyLedger& E = s.state().energy;
  EXPECT_NEAR(E.pair_normal_J, lost, 1e-3 * W);
  EXPECT_NEAR(E.dissipated_J(), lost, 1e-3 * W);
  std::printf("JKR impact: KE lost / W - 1 = %.2e, tally / KE lost - 1 = %.2e (W / KE = %.3f)\n", lost / W - 1,
              E.dissipated_J() / lost - 1, W / ke0);
}

// A bed poured into a closed box settles with cohesion (JKR: the pull-off is
// about a particle's weight; SJKR comparable), friction and EPSD rolling: the
// particles' mechanical energy lost, elastic energy with cohesion included,
// equals the tally within 1 %, the bound of Dissipation.SettlingBedBalances
// (the integrator's first-order error at damped contacts, the tangential
// springs' stiffness change).  Contacts form and break by the thousand here.
TEST(CohesionEnergy, SettlingCohesiveBedBalances) {
  for (const char* cohesion : {"jkr", "sjkr"}) {
    Model m;
    Interaction in;
    in.friction = 0.5;
    in.restitution = 0.5;
    in.rolling_friction = 0.05;
    in.surface_energy_J_m2 = 0.05;
    in.cohesion_energy_density_J_m3 = 2e4;
    m.materials.add(Material{"grains", 5e6, 0.3, 1000}, in);
    m.contact.rolling = "epsd";
    m.contact.cohesion = cohesion;
    m.domain.lo = {0, 0, 0};
    m.domain.hi = {0.03, 0.03, 0.06};
    for (int d = 0; d < 3; ++d) {
      Vec3 n{}, p{};
      n[d] = 1;
      m.walls.push_back(Wall::plane("lo" + std::to_string(d), p, n, 0));
      p[d] = m.domain.hi[d];
      m.walls.push_back(Wall::plane("hi" + std::to_string(d), p, -1.0 * n, 0));
    }
    m.dt_s = 1e-5;
    m.max_radius_m = 0.0015;
    m.energy_tally = true;
    Simulation s(m, 3);
    Fill f;
    f.region = Region::box({0.002, 0.002, 0.01}, {0.028, 0.028, 0.055});
    f.count = 300;
    f.size.kind = SizeDistribution::Kind::fixed;
    f.size.diameter_m = 0.003;
    f.velocity_jitter_m_s = 0.2;
    s.fill(f);
    s.refresh_forces();
    const double e0 = s.energies().total();
    s.run(15000);
    const Energies e = s.energies();
    const EnergyLedger& E = s.state().energy;
    EXPECT_LT(e.kinetic_translational_J, 0.05 * E.dissipated_J()) << cohesion << ": settled";
    const double residual = e0 - e.total() - E.dissipated_J();
    EXPECT_LT(std::fabs(residual), 0.01 * E.dissipated_J()) << cohesion << ": dissipated " << E.dissipated_J() << " residual "
                                                            << residual;
    std::printf("cohesive bed (%s): residual / dissipated = %.2e, elastic %.3e J\n", cohesion, residual / E.dissipated_J(),
                e.elastic_J);
  }
}

// A cohesive bed (JKR on particles and walls, a contact held in tension
// survives a checkpoint) resumed from a checkpoint equals the uninterrupted
// run bitwise: the cohesion history is state, saved and restored.
TEST(CohesionCheckpoint, ResumedJkrBedEqualsTheUninterruptedRun) {
  Model m;
  Interaction in;
  in.friction = 0.5;
  in.restitution = 0.5;
  in.surface_energy_J_m2 = 0.05;
  m.materials.add(Material{"grains", 5e6, 0.3, 1000}, in);
  m.contact.cohesion = "jkr";
  m.domain.lo = {0, 0, 0};
  m.domain.hi = {0.02, 0.02, 0.04};
  m.walls.push_back(Wall::plane("floor", {0, 0, 0}, {0, 0, 1}, 0));
  m.walls.push_back(Wall::plane("side", {0, 0, 0}, {1, 0, 0}, 0));
  m.dt_s = 1e-5;
  m.max_radius_m = 0.001;
  Fill f;
  f.region = Region::box({0.001, 0.001, 0.001}, {0.019, 0.019, 0.03});
  f.count = 200;
  f.size.diameter_m = 0.002;
  f.velocity_jitter_m_s = 0.1;
  Simulation a(m, 5);
  a.fill(f);
  a.run(12000);  // a bed on the floor
  const std::string path = (std::filesystem::temp_directory_path() / ("augur_cohesion_" + std::to_string(::getpid()) + ".bin")).string();
  app::write_checkpoint(path, a.state());
  int in_tension = 0;  // held at a negative overlap at the checkpoint
  {
    const State& st = a.state();
    for (std::size_t i = 0; i < st.particles.size(); ++i)
      for (std::int64_t k = st.pairs.offset[i]; k < st.pairs.offset[i + 1]; ++k) {
        const std::size_t j = st.pairs.j[static_cast<std::size_t>(k)] & kIndexMask;
        const double gap = norm(st.particles.x[i] - st.particles.x[j]) - st.particles.radius[i] - st.particles.radius[j];
        in_tension += st.pairs.cohesion[static_cast<std::size_t>(k)] > 0 && gap > 0 ? 1 : 0;
      }
  }
  a.run(2000);
  Simulation b(m, 5);
  b.restore(app::read_checkpoint(path));
  b.run(2000);
  std::filesystem::remove(path);
  EXPECT_GT(a.report().pair_contacts, 50);
  EXPECT_GT(in_tension, 0) << "contacts held in tension cross the checkpoint";
  EXPECT_EQ(a.state_hash(), b.state_hash());
  std::printf("JKR bed: %lld contacts, %d held in tension at the checkpoint\n", static_cast<long long>(a.report().pair_contacts),
              in_tension);
}

// `none` is the law as it was: the state of a case through every kind of
// contact, hashed without the (empty) cohesion history, equals the state hash
// the build before the cohesion piece gave for it (main 85bbb87, whose state
// had no cohesion field), with the piece left at its default and named.  A
// change to the contact law that changes results bitwise must update this
// number, saying so.
namespace {
// the state hash's bytes (dem/state_visit.hpp) without the cohesion history's two vectors
// and without the contact tally's six
// dissipation terms, whose definition changed after the constant below was measured
// (the second half of the step's work from the net kick, dem/forces.hpp chunk_finish):
// every other field, the trajectory included, is as main 85bbb87 had it
struct WithoutCohesion {
  Fnv1a h;
  ByteWriter<Fnv1a> w{h};
  template <class T>
  void operator()(const char* group, const char* name, const T& x) {
    const std::string_view n(name);
    const bool redefined = std::string_view(group) == "energy" &&
                           (n == "pair_normal_J" || n == "pair_tangential_J" || n == "pair_rolling_J" ||
                            n == "wall_normal_J" || n == "wall_tangential_J" || n == "wall_rolling_J");
    const bool added = std::string_view(group) == "ledger" && (n == "crossed" || n == "crossed_kg");  // walls' sides
    if (n != "cohesion" && !redefined && !added) w(group, name, x);
  }
};

// pairs, a turning drum (cylinder), a plane, a triangulated plane (mesh); two
// materials, polydisperse, friction, EPSD rolling, the tally on: the state hash
// after 30000 steps (0.3 s) on one thread
inline std::uint64_t legacy_case_hash(const char* cohesion) {
  using namespace augur;
  using namespace augur::dem;
  Model m;
  Interaction in;
  in.friction = 0.4;
  in.restitution = 0.6;
  in.rolling_friction = 0.05;
  m.materials.add(Material{"grains", 5e6, 0.3, 1200}, in);
  m.materials.add(Material{"steel", 2e8, 0.3, 7800}, in);
  Interaction wall = in;
  wall.friction = 0.3;
  m.materials.set_interaction(0, 1, wall);
  m.contact.rolling = "epsd";
  if (cohesion) m.contact.cohesion = cohesion;
  m.domain.lo = {-0.03, -0.03, -0.02};
  m.domain.hi = {0.03, 0.03, 0.02};
  m.gravity_m_s2 = {0, -9.81, 0};
  Wall drum = Wall::cylinder("drum", {0, 0, 0}, {0, 0, 1}, 0.025, true, 1);
  drum.extent_lo = -0.02;
  drum.extent_hi = 0.02;
  drum.motion.kind = WallMotion::Kind::rotate;
  drum.motion.axis = {0, 0, 1};
  drum.motion.omega_rad_s = 3.0;
  m.walls.push_back(drum);
  m.walls.push_back(Wall::plane("back", {0, 0, -0.015}, {0, 0, 1}, 1));
  // a triangulated front plane z = 0.015 facing -z, 4 x 4 squares
  std::vector<Vec3> v;
  std::vector<std::array<int, 3>> t;
  for (int a = 0; a <= 4; ++a)
    for (int b = 0; b <= 4; ++b) v.push_back({-0.03 + 0.015 * a, -0.03 + 0.015 * b, 0.015});
  for (int a = 0; a < 4; ++a)
    for (int b = 0; b < 4; ++b) {
      const int p = a * 5 + b;
      t.push_back({p, p + 1, p + 6});
      t.push_back({p, p + 6, p + 5});
    }
  m.walls.push_back(Wall::from_mesh("front", std::make_shared<TriMesh>(std::move(v), std::move(t)), 1));
  m.dt_s = 1e-5;
  m.max_radius_m = 0.0015;
  m.energy_tally = true;
  Simulation s(m, 7);
  Fill f;
  f.region = Region::box({-0.015, -0.015, -0.012}, {0.015, 0.015, 0.012});
  f.count = 250;
  f.size.kind = SizeDistribution::Kind::uniform;
  f.size.min_m = 0.0018;
  f.size.max_m = 0.003;
  f.velocity_jitter_m_s = 0.2;
  s.fill(f);
  s.run(30000);
  EXPECT_TRUE(s.state().pairs.cohesion.empty() && s.state().wall_contacts.cohesion.empty());
  WithoutCohesion without;
  visit(without, s.state());
  return without.h.value;
}
}  // namespace

TEST(CohesionNone, LeavesTheStateHashAsItWas) {
  // main 85bbb87 hashed this case, the six tally terms included, to 0x259d9aec6a742ee8;
  // without them the build of main before the tally's net-kick half (e6f3bd6) gave
  // 0x7acd35823a3ef46f; since the drum's contacts take its curvature into R* (dem/walls.hpp
  // wall_contact_radius, stop 20) the case, and this code with and without `cohesion: none`, give:
  constexpr std::uint64_t kBefore = 0xddd0077bc2902a58ULL;
  EXPECT_EQ(legacy_case_hash(nullptr), kBefore);
  EXPECT_EQ(legacy_case_hash("none"), kBefore);
}

// ------------------------------------------------------------------ loader --
namespace {
const std::string kScenario = R"(augur: 1
name: sticky
time: {end_s: 0.01, rayleigh_fraction: 0.2}
contact: {cohesion: jkr}
materials:
  - {name: grains, youngs_modulus_Pa: 5.0e6, poisson_ratio: 0.3, density_kg_m3: 1000}
  - {name: steel, youngs_modulus_Pa: 2.0e11, poisson_ratio: 0.3, density_kg_m3: 7800}
interactions:
  default: {friction: 0.5, restitution: 0.5, surface_energy_J_m2: 0.05}
  pairs:
    - {materials: [grains, steel], surface_energy_J_m2: 0.02}
domain: {lo_m: [0, 0, 0], hi_m: [0.02, 0.02, 0.04]}
walls:
  - {name: box, type: box, material: steel, lo_m: [0, 0, 0], hi_m: [0.02, 0.02, 0.04]}
fill:
  - {name: bed, region: {box: {lo_m: [0, 0, 0], hi_m: [0.02, 0.02, 0.04]}}, count: 100, material: grains,
     size: {diameter_m: 0.002}}
)";

std::string edit(std::string text, const std::string& from, const std::string& to) {
  const auto at = text.find(from);
  if (at == std::string::npos) throw std::logic_error("test setup: '" + from + "' not in the scenario");
  return text.replace(at, from.size(), to);
}

std::string error_of(const std::string& text) {
  try {
    app::parse_scenario(text, "sticky.yaml");
  } catch (const app::ScenarioError& e) {
    return e.what();
  }
  return "(no error)";
}
}  // namespace

// A scenario with cohesion loads (per pair, the wall's material too) and runs
// a few steps; bad values are refused with one message naming file, line, key,
// value and what is expected.
TEST(CohesionLoader, KeysAreReadWithTheirPieceAndBadValuesRefused) {
  app::Scenario sc = app::parse_scenario(kScenario, "sticky.yaml");
  EXPECT_EQ(sc.model.contact.cohesion, "jkr");
  EXPECT_DOUBLE_EQ(sc.model.materials.interaction(0, 0).surface_energy_J_m2, 0.05);
  EXPECT_DOUBLE_EQ(sc.model.materials.interaction(0, 1).surface_energy_J_m2, 0.02);
  EXPECT_DOUBLE_EQ(sc.model.materials.pair(1, 0).pi_gamma, kPi * 0.02);
  bool listed = false;
  for (const auto& p : sc.params)
    if (p.path == "interactions.default.surface_energy_J_m2") listed = p.unit == "J/m^2" && p.given;
  EXPECT_TRUE(listed) << "Scenario::params lists the key with its unit";
  {
    Simulation s(sc.model, sc.seed);
    Fill f;
    f.region = Region::box({0.002, 0.002, 0.002}, {0.018, 0.018, 0.03});
    f.count = 50;
    f.size.diameter_m = 0.002;
    s.fill(f);
    s.run(200);
    EXPECT_GT(s.state().time_s, 0);
  }
  const app::Scenario sj = app::parse_scenario(
      edit(edit(edit(kScenario, "cohesion: jkr", "cohesion: sjkr"), "surface_energy_J_m2: 0.05", "cohesion_energy_density_J_m3: 3.0e4"),
           "surface_energy_J_m2: 0.02", "cohesion_energy_density_J_m3: 1.0e4"),
      "sticky.yaml");
  EXPECT_DOUBLE_EQ(sj.model.materials.interaction(0, 1).cohesion_energy_density_J_m3, 1e4);

  struct Bad {
    const char* what;
    std::string text, expect;
  };
  const std::vector<Bad> bad = {
      {"negative surface energy", edit(kScenario, "surface_energy_J_m2: 0.05", "surface_energy_J_m2: -0.05"),
       R"(^sticky\.yaml:9: interactions\.default\.surface_energy_J_m2: '-0\.05'; expected a surface energy \(work of adhesion\) >= 0 \(J/m\^2\))"},
      {"negative pair surface energy", edit(kScenario, "surface_energy_J_m2: 0.02", "surface_energy_J_m2: -1"),
       R"(^sticky\.yaml:11: interactions\.pairs\[0\]\.surface_energy_J_m2: '-1'; expected a surface energy)"},
      {"no surface energy with jkr", edit(kScenario, ", surface_energy_J_m2: 0.05", ""),
       R"(^sticky\.yaml:9: interactions\.default\.surface_energy_J_m2: \(nothing\); expected a surface energy \(work of adhesion\) >= 0 \(J/m\^2\) \(required with contact\.cohesion: jkr\))"},
      {"surface energy without jkr", edit(kScenario, "cohesion: jkr", "cohesion: none"),
       R"(^sticky\.yaml:9: interactions\.default\.surface_energy_J_m2: '0\.05'; expected no surface_energy_J_m2 with contact\.cohesion: none \(it is the coefficient of contact: \{cohesion: jkr\}\))"},
      {"energy density with jkr", edit(kScenario, "surface_energy_J_m2: 0.02", "cohesion_energy_density_J_m3: 1.0e4"),
       R"(^sticky\.yaml:11: interactions\.pairs\[0\]\.cohesion_energy_density_J_m3: '1\.0e4'; expected no cohesion_energy_density_J_m3 with contact\.cohesion: jkr)"},
      {"negative energy density", edit(edit(kScenario, "cohesion: jkr", "cohesion: sjkr"), "surface_energy_J_m2: 0.05", "cohesion_energy_density_J_m3: -5"),
       R"(^sticky\.yaml:9: interactions\.default\.cohesion_energy_density_J_m3: '-5'; expected a cohesion energy density >= 0 \(J/m\^3\))"},
      {"unknown piece", edit(kScenario, "cohesion: jkr", "cohesion: glue"),
       R"(^sticky\.yaml:4: contact\.cohesion: 'glue'; expected one of none, sjkr, jkr)"},
      {"jkr with hooke", edit(kScenario, "cohesion: jkr", "normal: hooke, cohesion: jkr"),
       R"(^sticky\.yaml:4: contact\.cohesion: 'jkr'; expected a cohesion law that composes with normal: hooke \(the cohesion law 'jkr' does not compose with the normal law 'hooke'; it takes normal: hertz\))"},
  };
  for (const Bad& b : bad) {
    const std::string msg = error_of(b.text);
    EXPECT_TRUE(std::regex_search(msg, std::regex(b.expect))) << b.what << ":\n  got      " << msg << "\n  expected " << b.expect;
  }
}

// The registry: every cohesion piece is compiled with every composition it
// takes, on every instruction-set path; jkr with hooke is refused by name.
TEST(CohesionRegistry, EveryCompositionHasItsKernels) {
  for (const isa::Path path : {isa::Path::baseline, isa::Path::avx2, isa::Path::avx512})
    for (const auto& normal : normal_law_names())
      for (const auto& cohesion : cohesion_law_names()) {
        ContactModelSpec spec;
        spec.normal = normal;
        spec.cohesion = cohesion;
        spec.rolling = "epsd";
        if (normal == "hooke" && cohesion == "jkr") {
          EXPECT_THROW(find_contact_kernels(spec, path), std::invalid_argument);
          continue;
        }
        const ContactKernels k = find_contact_kernels(spec, path);
        EXPECT_TRUE(k.forces && k.forces_tally && k.elastic_energy && k.contact_reach) << normal << " " << cohesion;
        EXPECT_EQ(k.cohesion_history, cohesion == "jkr" ? 1 : 0);
      }
}
