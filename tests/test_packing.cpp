// Packing: monodisperse frictional spheres (mu = 0.5, e = 0.5) poured into a
// closed box under gravity settle at a solid fraction of 0.57-0.64 in the
// interior (random loose ~0.56-0.60 to random close 0.64 packing, for
// frictional spheres poured from rest typically 0.58-0.62).
//
// 3000 spheres d = 2 mm, soft (E = 5 MPa: the Hertz contact time at 0.5 m/s is
// 0.3 ms, dt = 1e-5 s), in a 24 x 24 mm box, released from a loose lattice
// 1.2 d apart, 0.5 s of settling.  The bed (20 d deep) loads the bottom
// contacts with ~20 m g, a Hertz overlap of ~1 % of R on average (the largest,
// in force chains, ~3 %): the compression adds ~1 % to the measured solid
// fraction, well inside the band.  Measured on a 60^3 point grid in the
// interior box 2 d clear of the side walls and floor and 3 d below the
// highest sphere centre.
//
// The band above cannot tell mu = 0.1 from mu = 1.0; the second test holds the
// settle case's solid fraction against LAMMPS's at three mu (below).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "bench/bench.hpp"
#include "bench/pour_case.hpp"
#include "bench/settle_case.hpp"
#include "verification_helpers.hpp"

using namespace augur;
using namespace augur::dem;
using namespace augur::dem::testing;

TEST(Packing, PouredFrictionalSpheresSolidFraction) {
  const double d = 2e-3, R = 0.5 * d, W = 12 * d;
  Model m;
  Interaction in;
  in.friction = 0.5;
  in.restitution = 0.5;
  m.materials.add(Material{"glass", 5e6, 0.3, 2500}, in);
  m.materials.set_all_interactions(in);
  m.gravity_m_s2 = {0, 0, -9.81};
  m.dt_s = 1e-5;
  m.max_radius_m = R;
  const double H = 40 * d;
  m.domain.lo = {-d, -d, -d};
  m.domain.hi = {W + d, W + d, H + d};
  m.walls.push_back(Wall::plane("floor", {0, 0, 0}, {0, 0, 1}, 0));
  m.walls.push_back(Wall::plane("lid", {0, 0, H}, {0, 0, -1}, 0));
  m.walls.push_back(Wall::plane("x0", {0, 0, 0}, {1, 0, 0}, 0));
  m.walls.push_back(Wall::plane("x1", {W, 0, 0}, {-1, 0, 0}, 0));
  m.walls.push_back(Wall::plane("y0", {0, 0, 0}, {0, 1, 0}, 0));
  m.walls.push_back(Wall::plane("y1", {0, W, 0}, {0, -1, 0}, 0));
  Simulation s(m, 3);
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> u(-1, 1);
  const double h = 1.2 * d;
  const int nx = 10, layers = 30;
  for (int k = 0; k < layers; ++k)
    for (int j = 0; j < nx; ++j)
      for (int i = 0; i < nx; ++i)
        s.add_particle(0, R, {0.6 * d + i * h + 0.05 * d * u(rng), 0.6 * d + j * h + 0.05 * d * u(rng), d + k * h},
                       {0.05 * u(rng), 0.05 * u(rng), 0.05 * u(rng)});
  const std::size_t n = s.state().particles.size();
  ASSERT_EQ(n, 3000u);
  s.run(50000);  // 0.5 s
  const auto& P = s.state().particles;
  ASSERT_EQ(P.size(), n);  // none escaped
  double vmax = 0, ztop = 0;
  for (std::size_t i = 0; i < n; ++i) {
    vmax = std::max(vmax, norm(P.v[i]));
    ztop = std::max(ztop, P.x[i].z);
  }
  // settled: nothing moves faster than 1 cm/s (free-fall speed from the start height is ~1 m/s)
  EXPECT_LT(vmax, 0.01);
  // interior box
  const Vec3 lo{2 * d, 2 * d, 2 * d}, hi{W - 2 * d, W - 2 * d, ztop - 3 * d};
  ASSERT_GT(hi.z - lo.z, 6 * d) << "bed too shallow: top centre at " << ztop;
  const int g = 60;
  std::vector<std::uint8_t> inside(static_cast<std::size_t>(g) * g * g, 0);
  const Vec3 step{(hi.x - lo.x) / g, (hi.y - lo.y) / g, (hi.z - lo.z) / g};
  for (std::size_t p = 0; p < n; ++p) {
    const Vec3 c = P.x[p];
    const double r = P.radius[p];
    int i0[3], i1[3];
    for (int a = 0; a < 3; ++a) {
      i0[a] = std::max(0, static_cast<int>(std::floor((c[a] - r - lo[a]) / step[a] - 0.5)));
      i1[a] = std::min(g - 1, static_cast<int>(std::ceil((c[a] + r - lo[a]) / step[a] - 0.5)));
    }
    for (int k = i0[2]; k <= i1[2]; ++k)
      for (int j = i0[1]; j <= i1[1]; ++j)
        for (int i = i0[0]; i <= i1[0]; ++i) {
          const Vec3 q{lo.x + (i + 0.5) * step.x, lo.y + (j + 0.5) * step.y, lo.z + (k + 0.5) * step.z};
          if (norm2(q - c) < r * r) inside[static_cast<std::size_t>((k * g + j) * g + i)] = 1;
        }
  }
  double count = 0;
  for (auto b : inside) count += b;
  const double phi = count / static_cast<double>(inside.size());
  std::printf("packing: %zu spheres, bed top centre %.1f d, interior %.1f d high, solid fraction %.4f, v_max %.2e m/s, max overlap %.4f R\n",
              n, ztop / d, (hi.z - lo.z) / d, phi, vmax, s.report().max_overlap_ratio);
  EXPECT_GT(phi, 0.57);
  EXPECT_LT(phi, 0.64);
}

// The settle case (bench/settle_case.hpp: spheres d = 2 mm, E 5 MPa, e 0.5, released
// from a jittered lattice into a closed box; here 1000 of them in 20 x 20 x 40 mm) at
// mu = 0.1, 0.5 and 1.0, against LAMMPS's solid fraction from the very same initial
// particles (tests/reference/settle_solid_fraction_lammps_n1000.csv, made by `augur
// bench settle`; PROVENANCE.md).  One seed's paired difference scatters by about
// 0.7 % (chaos: the codes' round-off grows until the beds differ grain by grain;
// -0.50 to +1.12 % at mu 0.1 and -1.22 to +0.59 % at mu 1.0 over four seeds), so the
// test compares the means over three seeds, within 1.5 % (about 3.5 times the mean's
// scatter).  LAMMPS's bed is 6.6 % denser at mu 0.1 than at 1.0, and 0.7 % between
// 0.5 and 1.0: Augur's means must fall with mu the same way (0.1 > 0.5 > 1.0).
TEST(Packing, SettleSolidFractionAgainstLammpsAcrossFriction) {
  const Csv ref = read_reference_csv("settle_solid_fraction_lammps_n1000.csv");
  const double mus[] = {0.1, 0.5, 1.0};
  double augur_mean[3] = {}, lammps_mean[3] = {};
  for (int k = 0; k < 3; ++k) {
    int n = 0;
    for (std::size_t row = 0; row < ref.rows.size(); ++row) {
      if (std::fabs(ref.num(row, "friction") - mus[k]) > 1e-12) continue;
      bench::SettleCase c;
      c.count = 1000;
      c.friction = mus[k];
      c.seed = static_cast<std::uint64_t>(ref.num(row, "seed"));
      Simulation sim(bench::settle_model(c), c.seed);
      sim.fill(bench::settle_fill(c));
      sim.refresh_forces();
      sim.run(c.steps);
      ASSERT_EQ(sim.state().particles.size(), 1000u);
      const double phi = bench::solid_fraction(c, sim.state().particles.x);
      std::printf("settle, 1000 spheres, mu %.1f, seed %llu: Augur %.4f, LAMMPS %.4f\n", mus[k],
                  static_cast<unsigned long long>(c.seed), phi, ref.num(row, "phi_lammps"));
      augur_mean[k] += phi;
      lammps_mean[k] += ref.num(row, "phi_lammps");
      ++n;
    }
    ASSERT_EQ(n, 3) << mus[k];
    augur_mean[k] /= n;
    lammps_mean[k] /= n;
    std::printf("mu %.1f: mean Augur %.4f, LAMMPS %.4f (%+.2f %%)\n", mus[k], augur_mean[k], lammps_mean[k],
                100 * (augur_mean[k] / lammps_mean[k] - 1));
    EXPECT_NEAR(augur_mean[k] / lammps_mean[k], 1.0, 0.015) << "mu " << mus[k];
  }
  EXPECT_GT(augur_mean[0], augur_mean[1]);
  EXPECT_GT(augur_mean[1], augur_mean[2]);
}

// Issue 10 item 4: the poured measuring cylinder (bench/pour_case.hpp: 1400 spheres d = 10 mm,
// rho 200 kg/m3, E 5 MPa, nu 0.25, e 0.5, mu 0.5, mu_r 0.3, poured as LAMMPS's fix pour
// inserts into 1 dm3) against LAMMPS from the very same pour, seeds 11-13
// (tests/reference/pour_lammps_n1400.csv, `augur bench pour`).  The goal is agreement within
// 1 % on the bulk density (strike-off at the rim) and on the interior solid fraction; measured
// on the three-seed means -0.15 % and +0.41 % (single seeds: -1.1 to +0.7 % and -0.34 to
// +1.48 %; LAMMPS's own means move by 0.1 % and 0.55 % with its input's coefficients
// rounded at the seventh digit, the resolution of three seeds).  A wrong restitution, friction or wall would move the
// bed by more: mu 0.1 against 0.5 moves the settled bed by 6 %, the insertion speed alone
// (Augur's inlet with and without fall_from_top, `augur bench pour`) by 2 %.
TEST(Packing, PourAgainstLammps) {
  const Csv ref = read_reference_csv("pour_lammps_n1400.csv");
  ASSERT_EQ(ref.rows.size(), 3u);
  double rho_a = 0, rho_l = 0, phi_a = 0, phi_l = 0;
  for (std::size_t row = 0; row < ref.rows.size(); ++row) {
    bench::PourCase c;
    c.seed = static_cast<std::uint64_t>(ref.num(row, "seed"));
    const bench::PourBed b = bench::measure_pour(c, bench::run_augur_pour(c, bench::pour_particles(c)));
    EXPECT_EQ(b.in_cylinder, c.count) << "nothing leaves the cylinder";
    std::printf("pour, seed %llu: bulk density Augur %.2f, LAMMPS %.2f kg/m3; interior phi Augur %.4f, LAMMPS %.4f\n",
                static_cast<unsigned long long>(c.seed), b.bulk_density_kg_m3, ref.num(row, "bulk_density_lammps_kg_m3"),
                b.interior_solid_fraction, ref.num(row, "phi_interior_lammps"));
    rho_a += b.bulk_density_kg_m3 / 3, phi_a += b.interior_solid_fraction / 3;
    rho_l += ref.num(row, "bulk_density_lammps_kg_m3") / 3, phi_l += ref.num(row, "phi_interior_lammps") / 3;
  }
  std::printf("means: bulk density %+.2f %%, interior phi %+.2f %%\n", 100 * (rho_a / rho_l - 1), 100 * (phi_a / phi_l - 1));
  EXPECT_NEAR(rho_a / rho_l, 1.0, 0.01);
  EXPECT_NEAR(phi_a / phi_l, 1.0, 0.01);
}
