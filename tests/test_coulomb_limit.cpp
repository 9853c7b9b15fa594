// The Coulomb limit as a named choice (contact.coulomb_limit: total | elastic,
// dem/material.hpp CoulombLimit; issue 10 item 3): the default is elastic, the
// rigid-body result; total is the peer codes' (LIGGGHTS xmu fabs(Fn), LAMMPS
// fabs(Fntot)), not the default because its energy tally is not exact (below,
// ObliqueImpactEnergyBalance); the choice reaches
// every pair as a run-time coefficient (PairCoeffs::coulomb_total), not a
// compiled piece; the loader reads it like the other contact keys.  The
// physics of each choice: ChungOoi.Test6_TotalCoulombLimitInGrossSliding.
#include <gtest/gtest.h>

#include <string>

#include "app/scenario.hpp"
#include "dem/contact/registry.hpp"
#include "dem/simulation.hpp"

using namespace augur;
using namespace augur::dem;

namespace {

const std::string kBase = R"(augur: 1
name: climit
time: {end_s: 0.01, rayleigh_fraction: 0.2}
contact: {rolling_torque_on_walls: true}
materials:
  - {name: grains, youngs_modulus_Pa: 5.0e6, poisson_ratio: 0.3, density_kg_m3: 1000}
interactions:
  default: {friction: 0.5, restitution: 0.5}
domain: {lo_m: [0, 0, 0], hi_m: [0.02, 0.02, 0.04]}
walls:
  - {name: box, type: box, material: grains, lo_m: [0, 0, 0], hi_m: [0.02, 0.02, 0.04]}
fill:
  - {name: bed, region: {box: {lo_m: [0, 0, 0], hi_m: [0.02, 0.02, 0.04]}}, count: 50, material: grains,
     size: {diameter_m: 0.002}}
)";

std::string with(const std::string& contact) {
  std::string text = kBase;
  const std::string from = "contact: {rolling_torque_on_walls: true}";
  return text.replace(text.find(from), from.size(), contact);
}

const app::ScenarioParam* param(const app::Scenario& sc, const std::string& path) {
  for (const auto& p : sc.params)
    if (p.path == path) return &p;
  return nullptr;
}

}  // namespace

// The default, everywhere a run's contact law is made: the spec, a material
// table's pairs, a scenario without the key (and `augur params` shows it as
// the default), and the description in logs and summaries.
TEST(CoulombLimit, TheDefaultIsElastic) {
  EXPECT_EQ(ContactModelSpec{}.coulomb_limit, CoulombLimit::elastic);
  MaterialTable t;
  t.add(Material{"a", 5e6, 0.3, 1000});
  EXPECT_EQ(t.pair(0, 0).coulomb_total, 0.0);
  EXPECT_EQ(PairCoeffs{}.coulomb_total, 0.0);
  const app::Scenario sc = app::parse_scenario(kBase, "climit.yaml");
  EXPECT_EQ(sc.model.contact.coulomb_limit, CoulombLimit::elastic);
  const app::ScenarioParam* p = param(sc, "contact.coulomb_limit");
  ASSERT_NE(p, nullptr) << "augur params lists contact.coulomb_limit";
  EXPECT_EQ(p->value, "elastic");
  EXPECT_FALSE(p->given);
  EXPECT_NE(p->expected.find("elastic, total"), std::string::npos) << p->expected;
  EXPECT_EQ(describe(sc.model.contact), "hertz / restitution / mindlin / none / none, coulomb_limit elastic");
}

// The choice reaches every pair of the run: the Simulation writes the spec's
// choice into its material table (also for materials added before or after).
TEST(CoulombLimit, TheSpecReachesEveryPair) {
  Model m;
  m.materials.add(Material{"a", 5e6, 0.3, 1000});
  m.materials.add(Material{"b", 7e6, 0.25, 2000});
  m.contact.coulomb_limit = CoulombLimit::total;
  m.dt_s = 1e-5;
  m.max_radius_m = 1e-3;
  m.domain.lo = {0, 0, 0};
  m.domain.hi = {1, 1, 1};
  const Simulation sim(m, 1);
  for (int a = 0; a < 2; ++a)
    for (int b = 0; b < 2; ++b) EXPECT_EQ(sim.model().materials.pair(a, b).coulomb_total, 1.0) << a << b;
  MaterialTable t = m.materials;
  t.set_coulomb_limit(CoulombLimit::total);
  t.add(Material{"c", 1e7, 0.3, 500});
  EXPECT_EQ(t.pair(2, 0).coulomb_total, 1.0) << "a material added later takes the table's choice";
  EXPECT_EQ(t.coulomb_limit(), CoulombLimit::total);
  EXPECT_EQ(describe(sim.model().contact), "hertz / restitution / mindlin / none / none, coulomb_limit total");
}

// The key: both values, the value shown by augur params, and a bad value
// refused with the loader's file:line: key: 'value'; expected ... message.
TEST(CoulombLimitLoader, GoodValuesAndTheRefusal) {
  const app::Scenario total = app::parse_scenario(with("contact: {coulomb_limit: total}"), "climit.yaml");
  EXPECT_EQ(total.model.contact.coulomb_limit, CoulombLimit::total);
  const app::Scenario elastic = app::parse_scenario(with("contact: {coulomb_limit: elastic}"), "climit.yaml");
  EXPECT_EQ(elastic.model.contact.coulomb_limit, CoulombLimit::elastic);
  const app::ScenarioParam* p = param(elastic, "contact.coulomb_limit");
  ASSERT_NE(p, nullptr);
  EXPECT_EQ(p->value, "elastic");
  EXPECT_TRUE(p->given);
  EXPECT_EQ(p->line, 4);
  // an override, as --set gives it
  const app::Scenario set = app::parse_scenario(kBase, "climit.yaml", {"contact.coulomb_limit=elastic"});
  EXPECT_EQ(set.model.contact.coulomb_limit, CoulombLimit::elastic);
  std::string what = "(no error)";
  try {
    app::parse_scenario(with("contact: {coulomb_limit: elastc}"), "climit.yaml");
  } catch (const app::ScenarioError& e) {
    what = e.what();
  }
  EXPECT_NE(what.find("climit.yaml:4: contact.coulomb_limit: 'elastc'"), std::string::npos) << what;
  EXPECT_NE(what.find("one of elastic, total"), std::string::npos) << what;
}

// The energy tally with each limit: an oblique impact in gross sliding (the Chung & Ooi test 6
// sphere, aluminium R = 2.5 mm, v = (1, 0, -0.2) m/s on a rigid plane, no gravity), at three
// steps: initial energy = final energy + the tally after the sphere has left.  elastic:
// within 1e-4 of the initial energy (measured +5.4e-5, -1.0e-6, -1.2e-5 at 1e-6, 5e-7,
// 2.5e-7 s).  total: known failure, recorded, not asserted: the residual is -403, +6.4e-5
// and -82 x the initial energy (dem/contact/tangential.hpp: near separation the spring holds
// mu |F_n| / S_t with S_t -> 0, its energy has no bound, and the tally's terms for it are
// differences of huge numbers); the forces are the peer codes'.
TEST(CoulombLimit, ObliqueImpactEnergyBalance) {
  for (CoulombLimit lim : {CoulombLimit::elastic, CoulombLimit::total})
    for (double dt : {1e-6, 5e-7, 2.5e-7}) {
      Model m;
      Interaction in;
      in.friction = 0.4;
      in.restitution = 0.5;
      m.materials.add(Material{"aluminium", 7e10, 0.33, 2700}, in);
      m.materials.add(Material{"rigid", 1e30, 0.3, 7800}, in);
      m.materials.set_all_interactions(in);
      m.contact.coulomb_limit = lim;
      m.gravity_m_s2 = {0, 0, 0};
      m.dt_s = dt;
      m.max_radius_m = 0.0025;
      m.energy_tally = true;
      m.domain.lo = {-1, -1, -1};
      m.domain.hi = {1, 1, 1};
      m.walls.push_back(Wall::plane("floor", {0, 0, 0}, {0, 0, 1}, 1));
      Simulation s(m, 1);
      s.add_particle(0, 0.0025, {0, 0, 0.0025 + 1e-6}, {1.0, 0, -0.2}, {0, 0, 0});
      const double e0 = s.energies().total();
      bool touched = false;
      for (int k = 0; k < static_cast<int>(2e-4 / dt); ++k) {
        s.step();
        touched = touched || s.report().wall_contacts > 0;
      }
      ASSERT_TRUE(touched);
      ASSERT_EQ(s.report().wall_contacts, 0) << "the sphere has left";
      const double dissipated = s.state().energy.dissipated_J(), residual = e0 - s.energies().total() - dissipated;
      std::printf("oblique impact, coulomb_limit %s, dt %.2e s: dissipated %.4f of the energy, residual %+.3e of it\n",
                  coulomb_limit_name(lim), dt, dissipated / e0, residual / e0);
      if (lim == CoulombLimit::elastic) {
        EXPECT_LT(std::fabs(residual), 1e-4 * e0) << dt;
        EXPECT_GT(dissipated, 0.1 * e0) << "the impact slides: the tally has something to count";
      }
    }
}
