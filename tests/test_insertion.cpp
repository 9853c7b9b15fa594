// Size distributions (dem/insertion.hpp SizeDistribution) and what insertion
// delivers of them (issue 10 item 6: size-distribution statistics were untested).
//   sampling: each kind's draws against its closed-form mean, variance and mean
//     volume (uniform; the normal truncated to [min, max], whose moments follow
//     from the standard normal's density and distribution; a list by number, and
//     one given by mass fractions), within 4 standard errors of N = 200 000 draws;
//   placement: a fill by mass and an inlet into a region it keeps blocking deliver
//     the distribution itself: a particle that does not fit keeps its size for the
//     next try (a placement that drew again would favour the small sizes: tried
//     at the inlet below, it moves the mean diameter by -5.9 %, 8 standard errors).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>
#include <vector>

#include "dem/simulation.hpp"

using namespace augur;
using namespace augur::dem;

namespace {

constexpr double kPi = std::numbers::pi;

struct Moments {
  double n = 0, s1 = 0, s2 = 0, v1 = 0, v2 = 0;  // diameter sums; volume sums
  void add(double d) {
    const double v = kPi / 6 * d * d * d;
    n += 1, s1 += d, s2 += d * d, v1 += v, v2 += v * v;
  }
  double mean() const { return s1 / n; }
  double var() const { return s2 / n - mean() * mean(); }
  double mean_volume() const { return v1 / n; }
  double se_mean() const { return std::sqrt(var() / n); }
  double se_volume() const { return std::sqrt((v2 / n - mean_volume() * mean_volume()) / n); }
};

Moments draw(const SizeDistribution& s, int n, std::uint64_t seed = 7) {
  Rng rng(seed);
  Moments m;
  for (int k = 0; k < n; ++k) {
    const double d = s.sample_diameter(rng);
    EXPECT_GE(d, s.min_diameter());
    EXPECT_LE(d, s.max_diameter());
    m.add(d);
  }
  return m;
}

double phi(double x) { return std::exp(-0.5 * x * x) / std::sqrt(2 * kPi); }
double Phi(double x) { return 0.5 * std::erfc(-x / std::sqrt(2.0)); }

}  // namespace

TEST(SizeDistribution, UniformDrawsMatchTheClosedForm) {
  SizeDistribution s;
  s.kind = SizeDistribution::Kind::uniform;
  s.min_m = 1e-3, s.max_m = 3e-3;
  const Moments m = draw(s, 200000);
  const double a = s.min_m, b = s.max_m;
  const double var_ref = (b - a) * (b - a) / 12, v_ref = kPi / 6 * (b * b * b * b - a * a * a * a) / (4 * (b - a));
  EXPECT_NEAR(m.mean(), 0.5 * (a + b), 4 * m.se_mean());
  EXPECT_NEAR(m.var() / var_ref, 1.0, 0.01);  // SE of a variance: sqrt(0.8 / N) relative for a uniform, 2e-3
  EXPECT_NEAR(s.mean_volume() / v_ref, 1.0, 1e-12) << "mean_volume, the closed form";
  EXPECT_NEAR(m.mean_volume(), v_ref, 4 * m.se_volume());
}

// The normal truncated to [min, max]: with alpha = (min - mu)/sigma, beta = (max - mu)/sigma,
// Z = Phi(beta) - Phi(alpha):  mean = mu + sigma (phi(alpha) - phi(beta)) / Z,
// var = sigma^2 [1 + (alpha phi(alpha) - beta phi(beta)) / Z - ((phi(alpha) - phi(beta)) / Z)^2];
// the mean volume by a fine quadrature of d^3 against the density.
TEST(SizeDistribution, TruncatedNormalDrawsMatchTheClosedForm) {
  SizeDistribution s;
  s.kind = SizeDistribution::Kind::normal;
  s.mean_m = 2e-3, s.std_m = 0.6e-3, s.min_m = 1.2e-3, s.max_m = 3.5e-3;  // asymmetric truncation
  const Moments m = draw(s, 200000);
  const double al = (s.min_m - s.mean_m) / s.std_m, be = (s.max_m - s.mean_m) / s.std_m, Z = Phi(be) - Phi(al);
  const double q = (phi(al) - phi(be)) / Z;
  const double mean_ref = s.mean_m + s.std_m * q;
  const double var_ref = s.std_m * s.std_m * (1 + (al * phi(al) - be * phi(be)) / Z - q * q);
  double num = 0, den = 0;
  const int n = 200000;
  for (int k = 0; k < n; ++k) {  // midpoint rule
    const double d = s.min_m + (s.max_m - s.min_m) * (k + 0.5) / n, w = phi((d - s.mean_m) / s.std_m);
    num += w * d * d * d, den += w;
  }
  const double v_ref = kPi / 6 * num / den;
  std::printf("truncated normal: mean %.6e (closed form %.6e), sd %.6e (%.6e), mean volume %.6e (%.6e; mean_volume() %.6e)\n",
              m.mean(), mean_ref, std::sqrt(m.var()), std::sqrt(var_ref), m.mean_volume(), v_ref, s.mean_volume());
  EXPECT_GT(std::fabs(mean_ref - s.mean_m), 10 * m.se_mean()) << "the truncation moves the mean: the test can see it";
  EXPECT_NEAR(m.mean(), mean_ref, 4 * m.se_mean());
  EXPECT_NEAR(m.var() / var_ref, 1.0, 0.015);
  EXPECT_NEAR(s.mean_volume() / v_ref, 1.0, 2e-3) << "mean_volume's own quadrature (401 points)";
  EXPECT_NEAR(m.mean_volume(), v_ref, 4 * m.se_volume());
}

// A list by mass fractions: 20 / 30 / 50 % of the mass in 1, 2 and 4 mm spheres is
// 0.2/1 : 0.3/8 : 0.5/64 by number (mass_to_number_fractions); the draws' counts within 4
// binomial standard errors, and their mass fractions within 1 % absolute.
TEST(SizeDistribution, ListByMassFractionsDrawsItsNumberFractions) {
  SizeDistribution s;
  s.kind = SizeDistribution::Kind::list;
  s.values_m = {1e-3, 2e-3, 4e-3};
  const std::vector<double> mass = {0.2, 0.3, 0.5};
  s.fractions = SizeDistribution::mass_to_number_fractions(s.values_m, mass);
  const double w[3] = {0.2, 0.3 / 8, 0.5 / 64}, sum = w[0] + w[1] + w[2];
  for (int k = 0; k < 3; ++k) EXPECT_NEAR(s.fractions[static_cast<std::size_t>(k)], w[k] / sum, 1e-14);
  const int N = 200000;
  Rng rng(11);
  double count[3] = {}, m3[3] = {};
  for (int i = 0; i < N; ++i) {
    const double d = s.sample_diameter(rng);
    for (int k = 0; k < 3; ++k)
      if (d == s.values_m[static_cast<std::size_t>(k)]) count[k] += 1, m3[k] += d * d * d;
  }
  EXPECT_EQ(count[0] + count[1] + count[2], N) << "only the listed sizes";
  const double m_all = m3[0] + m3[1] + m3[2];
  for (int k = 0; k < 3; ++k) {
    const double p = s.fractions[static_cast<std::size_t>(k)];
    EXPECT_NEAR(count[k] / N, p, 4 * std::sqrt(p * (1 - p) / N)) << k;
    EXPECT_NEAR(m3[k] / m_all, mass[static_cast<std::size_t>(k)], 0.01) << k;
  }
  double v_ref = 0;
  for (int k = 0; k < 3; ++k) v_ref += s.fractions[static_cast<std::size_t>(k)] * kPi / 6 * std::pow(s.values_m[static_cast<std::size_t>(k)], 3);
  EXPECT_NEAR(s.mean_volume() / v_ref, 1.0, 1e-12);
}

namespace {

Model box_model() {
  Model m;
  Interaction in;
  in.friction = 0.3;
  in.restitution = 0.3;
  m.materials.add(Material{"grains", 5e6, 0.3, 1000}, in);
  m.gravity_m_s2 = {0, 0, -9.81};
  m.dt_s = 2e-5;
  m.max_radius_m = 2e-3;
  m.domain.lo = {0, 0, 0};
  m.domain.hi = {0.04, 0.04, 0.2};
  m.domain.periodic = {true, true, false};  // nothing leaves: every particle inserted is counted
  m.walls.push_back(Wall::plane("floor", {0, 0, 0}, {0, 0, 1}, 0));
  return m;
}

SizeDistribution wide_uniform() {
  SizeDistribution s;
  s.kind = SizeDistribution::Kind::uniform;
  s.min_m = 1e-3, s.max_m = 4e-3;
  return s;
}

Moments delivered(const Simulation& sim) {
  Moments m;
  for (double r : sim.state().particles.radius) m.add(2 * r);
  return m;
}

}  // namespace

// A fill by mass (solid fraction 0.18 of the region; it jams at 0.22 with these sizes: random placement retries many times
// for the large sizes near the end) delivers the distribution: mean diameter and mean volume
// within 4 standard errors of the closed forms.
TEST(Insertion, AFillByMassDeliversItsSizeDistribution) {
  const Model m = box_model();
  Simulation sim(m, 3);
  Fill f;
  f.name = "bed";
  f.region = Region::box({0, 0, 0}, {0.04, 0.04, 0.05});
  f.size = wide_uniform();
  f.mass_kg = 0.18 * 0.04 * 0.04 * 0.05 * 1000;
  sim.fill(f);
  const Moments d = delivered(sim);
  const double a = f.size.min_m, b = f.size.max_m;
  std::printf("fill: %g particles, mean diameter %.4e m (closed form %.4e, se %.1e)\n", d.n, d.mean(), 0.5 * (a + b), d.se_mean());
  EXPECT_GT(d.n, 500);
  EXPECT_NEAR(d.mean(), 0.5 * (a + b), 4 * d.se_mean());
  EXPECT_NEAR(d.mean_volume(), f.size.mean_volume(), 4 * d.se_volume());
  double mass = 0;
  for (double x : sim.state().particles.mass) mass += x;
  EXPECT_NEAR(mass, f.mass_kg, 0.5 * 1000 * kPi / 6 * b * b * b) << "within half the largest particle";
}

// An inlet whose region its particles keep filling (0.2 kg/s into a 20 x 20 x 10 mm box for
// 0.6 s: it places 19 g of the 120 g due, blocked most of the time) delivers the distribution
// too (measured +1.0 standard error off the closed-form mean).
TEST(Insertion, ABlockedInletDeliversItsSizeDistribution) {
  Model m = box_model();
  Inlet in;
  in.name = "hopper";
  in.region = Region::box({0.01, 0.01, 0.17}, {0.03, 0.03, 0.18});
  in.mass_rate_kg_s = 0.2;
  in.size = wide_uniform();
  in.velocity_m_s = {0, 0, -0.2};
  m.inlets.push_back(in);
  Simulation sim(m, 5);
  sim.run(30000);  // 0.6 s
  const Moments d = delivered(sim);
  const MassLedger& L = sim.state().ledger;
  const double due = in.mass_rate_kg_s * 0.6;
  std::printf("inlet: %g particles, %.4g of %.4g kg due (blocked: backlog %.3g kg), mean diameter %.4e m (closed form %.4e, se %.1e)\n",
              d.n, L.inserted_kg, due, L.inlet_debt_kg[0], d.mean(), 0.5 * (in.size.min_m + in.size.max_m), d.se_mean());
  EXPECT_EQ(L.lost, 0);
  EXPECT_EQ(static_cast<double>(L.inserted), d.n);
  EXPECT_GT(d.n, 1500);
  EXPECT_GT(L.inlet_debt_kg[0], 0.1 * due) << "the inlet was blocked: the case tests placement under contention";
  EXPECT_NEAR(d.mean(), 0.5 * (in.size.min_m + in.size.max_m), 4 * d.se_mean());
  EXPECT_NEAR(d.mean_volume(), in.size.mean_volume(), 4 * d.se_volume());
}

// fall_from_top (dem::Inlet): each particle starts at the speed of a fall from the region's
// top, as LAMMPS's fix pour inserts, so that every particle of the stream, wherever it
// appeared, keeps v_z^2 = v_z0^2 + 2 g (z_top - z) in free fall (up to the half kick between
// the step's stored velocity and position); the horizontal velocity stays as given.  Without it, particles
// placed low in the region fall slower than that.
TEST(Insertion, AnInletFallingFromTheTopPoursAsFixPour) {
  for (bool fall : {true, false}) {
    Model m = box_model();
    m.domain.hi.z = 2.0;
    Inlet in;
    in.name = "pour";
    in.region = Region::box({0.005, 0.005, 1.90}, {0.035, 0.035, 1.98});
    in.mass_rate_kg_s = 0.05;
    in.size = wide_uniform();
    in.velocity_m_s = {0.1, 0, -0.3};
    in.fall_from_top = fall;
    m.inlets.push_back(in);
    Simulation sim(m, 3);
    sim.run(5000);  // 0.1 s: the first particles have fallen 0.08 m, none has landed
    const Particles& P = sim.state().particles;
    ASSERT_GT(P.size(), 20u);
    double worst = 0, slow = 0;
    for (std::size_t i = 0; i < P.size(); ++i) {
      if (fall) {
        EXPECT_EQ(P.v[i].x, 0.1) << "no collision in the stream";  // (without, the fast ones hit the slow)
      }
      const double vz = -std::sqrt(0.09 + 2 * 9.81 * (1.98 - P.x[i].z));
      worst = std::max(worst, std::fabs(P.v[i].z - vz));
      slow = std::max(slow, 1 - P.v[i].z / vz);
    }
    std::printf("fall_from_top %d: %zu particles, worst |v_z - stream| %.3g m/s, slowest %.2f below the stream\n", fall,
                P.size(), worst, slow);
    // the step's velocity and position are half a kick apart: g dt / 2 = 1e-4 m/s
    if (fall) {
      EXPECT_LT(worst, 9.81 * m.dt_s) << "fall_from_top";
    } else {
      EXPECT_GT(slow, 0.3) << "without fall_from_top a particle placed low starts at -0.3 m/s";
    }
  }
}
