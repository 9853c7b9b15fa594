// Conservation laws of the integrator and the contact kernels.
//
//  * Energy: an elastic (e = 1), frictionless granular gas in a periodic box
//    (and in a closed box of analytic walls), no gravity, conserves kinetic +
//    elastic energy (Simulation::energies()) within 0.1 % over 1e5 steps.
//  * Linear momentum: the same gas with friction, damping and rolling
//    resistance in a periodic box (no walls) keeps its momentum to round-off,
//    with 1 and 2 threads.
//  * Angular momentum about an arbitrary point: a two-sphere oblique frictional
//    collision with spins (different radii and densities, EPSD rolling) keeps
//    sum(x x m v + I w) to round-off.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "verification_helpers.hpp"

using namespace augur;
using namespace augur::dem;
using namespace augur::dem::testing;

namespace {

constexpr double kR = 1e-3, kRho = 2500, kE = 1e7;

// n spheres on a jittered lattice in the cube [0, L]^3 with random velocities
// of about v0 per component (zero total momentum is not imposed).
Simulation make_gas(const ContactModelSpec& spec, const Interaction& in, int per_side, double L, double v0, bool walls,
                    double dt) {
  Model m;
  m.materials.add(Material{"glass", kE, 0.3, kRho}, in);
  m.materials.set_all_interactions(in);
  m.contact = spec;
  m.gravity_m_s2 = {0, 0, 0};
  m.dt_s = dt;
  m.max_radius_m = kR;
  m.domain.lo = {0, 0, 0};
  m.domain.hi = {L, L, L};
  if (walls) {
    m.domain.lo = {-0.1 * L, -0.1 * L, -0.1 * L};
    m.domain.hi = {1.1 * L, 1.1 * L, 1.1 * L};
    for (int a = 0; a < 3; ++a) {
      Vec3 n{}, p{};
      n[a] = 1;
      m.walls.push_back(Wall::plane("lo", p, n, 0));
      n[a] = -1;
      p[a] = L;
      m.walls.push_back(Wall::plane("hi", p, n, 0));
    }
  } else {
    m.domain.periodic = {true, true, true};
  }
  Simulation s(m, 7);
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> u(-1, 1);
  const double h = L / per_side;
  for (int k = 0; k < per_side; ++k)
    for (int j = 0; j < per_side; ++j)
      for (int i = 0; i < per_side; ++i) {
        const Vec3 x{(i + 0.5) * h + 0.2 * (h - 2 * kR) * u(rng), (j + 0.5) * h + 0.2 * (h - 2 * kR) * u(rng),
                     (k + 0.5) * h + 0.2 * (h - 2 * kR) * u(rng)};
        s.add_particle(0, kR, x, {v0 * u(rng), v0 * u(rng), v0 * u(rng)}, {100 * u(rng), 100 * u(rng), 100 * u(rng)});
      }
  return s;
}

// Hertz contact time of two spheres of the gas meeting at relative speed v.
double gas_contact_time(double v) {
  const double m = sphere_mass(kRho, kR);
  return hertz_impact(kE / (2 * (1 - 0.09)), kR / 2, m / 2, v).t_c;
}

Vec3 momentum(const Simulation& s) {
  const auto& P = s.state().particles;
  Vec3 p;
  for (std::size_t i = 0; i < P.size(); ++i) p += P.mass[i] * P.v[i];
  return p;
}

double momentum_scale(const Simulation& s) {
  const auto& P = s.state().particles;
  double q = 0;
  for (std::size_t i = 0; i < P.size(); ++i) q += P.mass[i] * norm(P.v[i]);
  return q;
}

}  // namespace

// 343 spheres (7^3), solid fraction 0.1, |v| ~ 1 m/s, dt = t_c(2 m/s) / 100:
// ~100 mean free times, ~2e4 collisions.  Velocity Verlet is symplectic for
// the conservative Hertz force, so the energy error stays bounded (O(dt^2)
// during contacts, no drift); 0.1 % is the brief's tolerance, measured ~1e-5.
TEST(Conservation, ElasticGasEnergyPeriodicBox) {
  ContactModelSpec spec;
  spec.damping = "none";
  spec.tangential = "none";
  Interaction in;
  in.restitution = 1.0;
  in.friction = 0;
  const double L = 7 * 2 * kR * std::cbrt(4.0 / 3.0 * 3.14159265358979 / 8 / 0.1);  // solid fraction 0.1
  Simulation s = make_gas(spec, in, 7, L, 1.0, false, gas_contact_time(2.0) / 100);
  s.refresh_forces();
  const double e0 = s.energies().total();
  const double rot0 = s.energies().kinetic_rotational_J;
  double worst = 0;
  std::int64_t contacts = 0;
  for (int block = 0; block < 100; ++block) {
    for (int k = 0; k < 1000; ++k) {
      s.step();
      contacts += s.report().pair_contacts;
    }
    worst = std::max(worst, std::fabs(s.energies().total() / e0 - 1));
  }
  const Energies e = s.energies();
  std::printf("periodic gas: %zu spheres, %lld contact-steps, max |dE/E| = %.3e (elastic now %.2e of E)\n",
              s.state().particles.size(), static_cast<long long>(contacts), worst, e.elastic_J / e0);
  EXPECT_EQ(s.state().particles.size(), 343u);
  EXPECT_GT(contacts, 100000);  // collisions really happened (~30 steps each)
  EXPECT_LT(worst, 1e-3);
  // frictionless: spins untouched
  EXPECT_NEAR(e.kinetic_rotational_J / rot0, 1.0, 1e-12);
}

// The same in a closed box of six analytic plane walls (sphere-wall contacts
// conserve energy too): 1e5 steps, 0.1 %.
TEST(Conservation, ElasticGasEnergyClosedBox) {
  ContactModelSpec spec;
  spec.damping = "none";
  spec.tangential = "none";
  Interaction in;
  in.restitution = 1.0;
  in.friction = 0;
  const double L = 7 * 2 * kR * std::cbrt(4.0 / 3.0 * 3.14159265358979 / 8 / 0.1);
  Simulation s = make_gas(spec, in, 7, L, 1.0, true, gas_contact_time(2.0) / 100);
  s.refresh_forces();
  const double e0 = s.energies().total();
  double worst = 0;
  std::int64_t wall_contacts = 0;
  for (int block = 0; block < 100; ++block) {
    for (int k = 0; k < 1000; ++k) {
      s.step();
      wall_contacts += s.report().wall_contacts;
    }
    worst = std::max(worst, std::fabs(s.energies().total() / e0 - 1));
  }
  std::printf("closed-box gas: max |dE/E| = %.3e, wall contact-steps %lld\n", worst, static_cast<long long>(wall_contacts));
  EXPECT_EQ(s.state().particles.size(), 343u);  // none escaped
  EXPECT_GT(wall_contacts, 1000);
  EXPECT_LT(worst, 1e-3);
}

// Frictional, inelastic, with rolling resistance, periodic, no walls: the
// total momentum changes only by round-off (1e-12 of sum m|v| over 1e4 steps;
// each step adds ~1e-16 relative per contact force pair), with 1 and 2 threads.
TEST(Conservation, MomentumPeriodicBox) {
  ContactModelSpec spec;
  spec.rolling = "epsd";
  Interaction in;
  in.restitution = 0.5;
  in.friction = 0.5;
  in.rolling_friction = 0.1;
  const double L = 6 * 2 * kR * std::cbrt(4.0 / 3.0 * 3.14159265358979 / 8 / 0.2);  // denser: solid fraction 0.2
  for (const int threads : {1, 2}) {
    Simulation s = make_gas(spec, in, 6, L, 1.0, false, gas_contact_time(2.0) / 50);
    s.set_threads(threads);
    s.refresh_forces();
    const Vec3 p0 = momentum(s);
    const double q0 = momentum_scale(s);
    std::int64_t contacts = 0;
    for (int k = 0; k < 10000; ++k) {
      s.step();
      contacts += s.report().pair_contacts;
    }
    const double err = norm(momentum(s) - p0) / q0;
    std::printf("momentum, %d thread(s): |dP| / sum m|v| = %.2e, sum m|v| now %.3f of start, %lld contact-steps\n",
                threads, err, momentum_scale(s) / q0, static_cast<long long>(contacts));
    EXPECT_GT(contacts, 10000);
    EXPECT_LT(momentum_scale(s), 0.9 * q0);  // it dissipated: the contacts did work
    EXPECT_LT(err, 1e-12) << threads << " threads";
  }
}

// Two spheres (R 1 mm and 1.5 mm, densities 2500 and 7800), oblique frictional
// impact with spins, EPSD rolling: angular momentum about (0.3, -0.2, 0.1) m
// is conserved to round-off (1e-12 of sum |x| m|v| + I|w|): pair torques
// a_i (F_t x n) + a_j (F_t x n) cancel the moment (x_i - x_j) x F exactly
// because a_i + a_j = |x_i - x_j|, and velocity Verlet preserves it exactly.
TEST(Conservation, AngularMomentumTwoSphereObliqueCollision) {
  Model m;
  Interaction in;
  in.restitution = 0.5;
  in.friction = 0.4;
  in.rolling_friction = 0.05;
  m.materials.add(Material{"a", 1e8, 0.3, 2500}, in);
  m.materials.add(Material{"b", 2e8, 0.25, 7800}, in);
  m.materials.set_all_interactions(in);
  m.contact.rolling = "epsd";
  m.gravity_m_s2 = {0, 0, 0};
  m.dt_s = 2e-7;
  m.max_radius_m = 1.5e-3;
  m.domain.lo = {-1, -1, -1};
  m.domain.hi = {1, 1, 1};
  Simulation s(m, 1);
  s.add_particle(0, 1e-3, {-1.3e-3, 0.4e-3, 0.2e-3}, {1.0, 0.1, -0.2}, {50, -120, 300});
  s.add_particle(1, 1.5e-3, {1.3e-3, -0.3e-3, -0.1e-3}, {-0.5, 0.2, 0.3}, {-80, 40, 10});
  const Vec3 o{0.3, -0.2, 0.1};
  auto angular = [&](double& scale) {
    const auto& P = s.state().particles;
    Vec3 L;
    scale = 0;
    for (std::size_t i = 0; i < P.size(); ++i) {
      const Vec3 r = P.x[i] - o;
      const double I = 1.0 / P.inv_inertia[i];
      L += P.mass[i] * cross(r, P.v[i]) + I * P.omega[i];
      scale += P.mass[i] * norm(r) * norm(P.v[i]) + I * norm(P.omega[i]);
    }
    return L;
  };
  double scale0;
  const Vec3 L0 = angular(scale0);
  bool touched = false;
  int contact_steps = 0;
  for (int k = 0; k < 200000; ++k) {
    s.step();
    if (s.report().pair_contacts > 0) {
      touched = true;
      ++contact_steps;
    } else if (touched) {
      break;
    }
  }
  double scale;
  const Vec3 L = angular(scale);
  const auto& P = s.state().particles;
  const std::size_t i = index_of(s, 0);
  std::printf("angular momentum: |dL| / scale = %.2e over %d contact steps; spin of sphere 0 changed by %.1f rad/s\n",
              norm(L - L0) / scale0, contact_steps, norm(P.omega[i] - Vec3{50, -120, 300}));
  ASSERT_TRUE(touched);
  EXPECT_GT(contact_steps, 100);
  // the collision did change the spins (friction acted), so the check is not vacuous
  EXPECT_GT(norm(P.omega[i] - Vec3{50, -120, 300}), 10.0);
  EXPECT_LT(norm(L - L0) / scale0, 1e-12);
}

// The force loop split over threads (side buffers for partners owned by
// another thread) gives the forces and torques of the serial loop, to
// round-off (1e-12 of the largest force; measured: bitwise equal), for 2, 3
// and 4 threads: the same state restored into fresh simulations, one refresh
// each.  With walls (closed box), friction and EPSD rolling.  (A refresh is
// not idempotent with dashpots: the Coulomb cap re-applied to spring +
// dashpot turns a sliding force towards -v_t, an O(dt)-like change, so both
// sides start from the same restored state.)
TEST(Conservation, ThreadedForcesEqualSerial) {
  ContactModelSpec spec;
  spec.rolling = "epsd";
  Interaction in;
  in.restitution = 0.5;
  in.friction = 0.5;
  in.rolling_friction = 0.1;
  const double L = 6 * 2 * kR * std::cbrt(4.0 / 3.0 * 3.14159265358979 / 8 / 0.3);
  Simulation s = make_gas(spec, in, 6, L, 1.0, true, gas_contact_time(2.0) / 50);
  s.run(3000);
  // the serial reference: the same state restored into a fresh simulation
  Simulation s1(s.model(), 7);
  s1.restore(s.state());
  s1.refresh_forces();
  const auto& P0 = s1.state().particles;
  double fscale = 0, tscale = 0;
  for (std::size_t i = 0; i < P0.size(); ++i) {
    fscale = std::max(fscale, norm(P0.f[i]));
    tscale = std::max(tscale, norm(P0.torque[i]));
  }
  ASSERT_GT(s1.report().pair_contacts, 20);
  for (const int threads : {2, 3, 4}) {
    Simulation t(s.model(), 7);
    t.restore(s.state());
    t.set_threads(threads);
    t.refresh_forces();
    const auto& P = t.state().particles;
    ASSERT_EQ(P.size(), P0.size());
    double df = 0, dtq = 0;
    for (std::size_t i = 0; i < P.size(); ++i) {
      const std::size_t j = index_of(s1, P.id[i]);
      df = std::max(df, norm(P.f[i] - P0.f[j]));
      dtq = std::max(dtq, norm(P.torque[i] - P0.torque[j]));
    }
    std::printf("%d threads: max |df| / max|f| = %.2e, max |dt| / max|t| = %.2e (%lld pair contacts)\n", threads,
                df / fscale, dtq / tscale, static_cast<long long>(t.report().pair_contacts));
    EXPECT_EQ(t.report().pair_contacts, s1.report().pair_contacts);
    EXPECT_EQ(t.report().wall_contacts, s1.report().wall_contacts);
    EXPECT_LT(df, 1e-12 * fscale) << threads;
    EXPECT_LT(dtq, 1e-12 * tscale) << threads;
  }
}
