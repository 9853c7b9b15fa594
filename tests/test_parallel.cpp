// The parallel step (dem/team.hpp, dem/forces.hpp) and the dissipation tally
// as a compiled piece (Model::energy_tally):
//   - the team runs every chunk of every phase exactly once, phase by phase,
//     however its members are delayed;
//   - a run's state hash depends on the thread count only: the same when a
//     thread of this process competes for the cores with the run's threads;
//   - the tally observes and never steers: with and without it the particles
//     move bitwise identically, and only the ledger differs.
#include <gtest/gtest.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <random>
#include <thread>
#include <vector>

#include "dem/simulation.hpp"
#include "dem/team.hpp"

using namespace augur;
using namespace augur::dem;

namespace {

// 400 spheres poured into a closed box with friction and EPSD rolling (walls, history, several materials).
Model bed_model(bool tally) {
  Model m;
  Interaction in;
  in.friction = 0.5;
  in.restitution = 0.5;
  in.rolling_friction = 0.05;
  m.materials.add(Material{"grains", 5e6, 0.3, 1000}, in);
  m.materials.add(Material{"heavy", 8e6, 0.25, 2500}, in);
  m.materials.set_all_interactions(in);
  m.contact.rolling = "epsd";
  m.domain.lo = {0, 0, 0};
  m.domain.hi = {0.03, 0.03, 0.06};
  for (int d = 0; d < 3; ++d) {
    Vec3 n{}, p{};
    n[d] = 1;
    m.walls.push_back(Wall::plane("lo" + std::to_string(d), p, n, 0));
    p[d] = m.domain.hi[d];
    m.walls.push_back(Wall::plane("hi" + std::to_string(d), p, -1.0 * n, 1));
  }
  m.dt_s = 1e-5;
  m.max_radius_m = 0.0015;
  m.energy_tally = tally;
  return m;
}

Simulation poured_bed(bool tally, int threads) {
  Simulation s(bed_model(tally), 5);
  for (int mat = 0; mat < 2; ++mat) {
    Fill f;
    f.region = Region::box({0.002, 0.002, 0.01 + 0.022 * mat}, {0.028, 0.028, 0.03 + 0.025 * mat});
    f.count = 200;
    f.material = mat;
    f.size.kind = SizeDistribution::Kind::fixed;
    f.size.diameter_m = 0.003 - 0.0005 * mat;
    f.velocity_jitter_m_s = 0.2;
    s.fill(f);
  }
  s.set_threads(threads);
  s.refresh_forces();
  return s;
}

}  // namespace

TEST(Team, EveryChunkOncePhaseByPhaseHoweverMembersAreDelayed) {
  for (const int members : {1, 2, 3, 4}) {
    Team team(members);
    std::mt19937 rng(members);
    std::vector<std::atomic<int>> runs(64);
    std::atomic<int> order_errors{0}, by_helpers{0};
    for (int job = 0; job < 300; ++job) {
      const int n0 = 1 + static_cast<int>(rng() % 17), n1 = 1 + static_cast<int>(rng() % 23);
      for (auto& r : runs) r = 0;
      std::atomic<int> done0{0};
      const bool delay = job % 7 == 0;
      auto f = [&](int phase, int chunk, int member) {
        if (phase == 0) {
          runs[static_cast<std::size_t>(chunk)]++;
          done0++;
        } else {
          runs[static_cast<std::size_t>(32 + chunk)]++;
          if (done0.load() != n0) order_errors++;  // phase 1 began before phase 0 closed
        }
        if (member != 0) by_helpers++;
        // some work, so that the helpers take part; a member that loses its core in the middle of a chunk
        const auto t0 = std::chrono::steady_clock::now();
        while (std::chrono::steady_clock::now() - t0 < std::chrono::microseconds(5)) {
        }
        if (delay && member != 0 && chunk % 3 == 0) std::this_thread::sleep_for(std::chrono::microseconds(300));
      };
      team.run(f, {n0, n1});
      for (int c = 0; c < 32; ++c) {
        EXPECT_EQ(runs[static_cast<std::size_t>(c)].load(), c < n0 ? 1 : 0) << members << " members, job " << job;
        if (c < 23) {
          EXPECT_EQ(runs[static_cast<std::size_t>(32 + c)].load(), c < n1 ? 1 : 0) << members << " members, job " << job;
        }
      }
    }
    EXPECT_EQ(order_errors.load(), 0) << members << " members";
    std::printf("%d members: %d chunks run by helpers\n", members, by_helpers.load());
  }
}

TEST(Team, FreeCoresIsWithinTheCpuSet) {
  const int n = free_cores(50);
  EXPECT_GE(n, 1);
  EXPECT_LE(n, static_cast<int>(std::max(1u, std::thread::hardware_concurrency())));
}

// The same run with 1 and with 2 threads, each once alone and once with a
// spinning thread of this process taking cores away at random moments: one
// state hash per thread count.
TEST(Parallel, StateHashDependsOnTheThreadCountNotOnScheduling) {
  for (const int threads : {1, 2}) {
    std::uint64_t alone = 0;
    for (const bool busy : {false, true}) {
      std::atomic<bool> stop{false};
      std::thread spinner;
      if (busy)
        spinner = std::thread([&] {
          volatile double x = 1;
          while (!stop.load()) x = x * 1.0000001;
        });
      Simulation s = poured_bed(false, threads);
      s.run(8000);
      stop = true;
      if (spinner.joinable()) spinner.join();
      ASSERT_GT(s.report().pair_contacts, 100);
      if (!busy) alone = s.state_hash();
      else EXPECT_EQ(s.state_hash(), alone) << threads << " threads";
    }
  }
  // a third thread count, run twice
  Simulation a = poured_bed(false, 3), b = poured_bed(false, 3);
  a.run(1000);
  b.run(1000);
  EXPECT_EQ(a.state_hash(), b.state_hash());
}

// With and without the tally the particles and the contact history evolve
// bitwise identically (1 and 2 threads); only the dissipation ledger differs.
TEST(Parallel, TallyObservesAndNeverSteers) {
  for (const int threads : {1, 2}) {
    Simulation on = poured_bed(true, threads), off = poured_bed(false, threads);
    on.run(8000);
    off.run(8000);
    const Particles& P = on.state().particles;
    const Particles& Q = off.state().particles;
    ASSERT_EQ(P.size(), Q.size());
    auto same = [](const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
      return a.size() == b.size() && std::memcmp(a.data(), b.data(), a.size() * sizeof(Vec3)) == 0;
    };
    EXPECT_TRUE(same(P.x, Q.x)) << threads;
    EXPECT_TRUE(same(P.v, Q.v)) << threads;
    EXPECT_TRUE(same(P.omega, Q.omega)) << threads;
    EXPECT_TRUE(same(P.f, Q.f)) << threads;
    EXPECT_TRUE(same(on.state().pairs.xi, off.state().pairs.xi)) << threads;
    EXPECT_TRUE(same(on.state().pairs.m_roll, off.state().pairs.m_roll)) << threads;
    EXPECT_GT(on.state().energy.dissipated_J(), 0.0);
    EXPECT_EQ(off.state().energy.dissipated_J(), 0.0);
  }
}
