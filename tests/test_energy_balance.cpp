// Energy accounting: the contact-dissipation tally (dem/model.hpp EnergyLedger)
// against analytic results, the balance of an isolated settling bed, and the
// full balance of a motor-driven run (electrical energy in = every sink).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>

#include "dem/simulation.hpp"
#include "verification_helpers.hpp"

using namespace augur;
using namespace augur::dem;
using namespace augur::dem::testing;

namespace {

double kinetic(const Simulation& s) {
  const Energies e = s.energies();
  return e.kinetic_translational_J + e.kinetic_rotational_J;
}

// One sphere resting at its static Hertz overlap on the rigid plane z = 0, gravity -g z.
Simulation sphere_on_plane(const Interaction& in, const std::string& rolling, double R, const Vec3& v0, const Vec3& w0,
                           double dt) {
  Model m;
  m.materials.add(Material{"glass", 1e8, 0.3, 2500}, in);
  m.materials.add(rigid_material(), in);
  m.materials.set_all_interactions(in);
  m.contact.rolling = rolling;
  m.gravity_m_s2 = {0, 0, -9.81};
  m.dt_s = dt;
  m.max_radius_m = R;
  m.domain.lo = {-5, -1, -1};
  m.domain.hi = {20, 1, 1};
  m.walls.push_back(Wall::plane("floor", {0, 0, 0}, {0, 0, 1}, 1));
  m.energy_tally = true;
  const double mass = sphere_mass(2500, R), E_star = m.materials.pair(0, 1).E_star;
  const double delta0 = std::pow(mass * 9.81 / (4.0 / 3.0 * E_star * std::sqrt(R)), 2.0 / 3.0);
  Simulation s(m, 1);
  s.add_particle(0, R, {0, 0, R - delta0}, v0, w0);
  return s;
}

}  // namespace

// Head-on impact (Hertz and Hooke), e = 0.5, gravity off: the tally equals the
// kinetic energy lost, 1/2 m (v0^2 - v1^2) summed over both spheres, within
// 1e-3.  With the dashpot's work done at the mean of the drift velocities
// before and after the force (the second half from the net kick,
// dem/forces.hpp chunk_finish) the tally is the velocity-Verlet step's own
// dissipation; what is left is the integration error of the elastic force over
// a damped contact (without the second half the tally would be off by
// ~1/steps per contact).  50 steps per contact, a coarse DEM step, to show the
// bound holds there.
TEST(Dissipation, HeadOnImpactEqualsKineticEnergyLost) {
  for (const char* normal : {"hertz", "hooke"}) {
    PairSetup p;
    p.a = p.b = Material{"glass", 1e8, 0.3, 2500};
    p.interaction.restitution = 0.5;
    p.interaction.normal_stiffness_N_m = 2e5;
    p.contact.normal = normal;
    Model m;
    m.materials.add(p.a, p.interaction);
    m.contact = p.contact;
    const double R = 0.01, mass = sphere_mass(2500, R), v0 = 1.0;
    const HertzImpact h = hertz_impact(m.materials.pair(0, 0).E_star, R / 2, mass / 2, 2 * v0);
    const double t_c = std::string(normal) == "hertz" ? h.t_c : std::numbers::pi * std::sqrt(mass / 2 / 2e5);
    m.dt_s = t_c / 50;
    m.gravity_m_s2 = {0, 0, 0};
    m.max_radius_m = R;
    m.domain.lo = {-1, -1, -1};
    m.domain.hi = {1, 1, 1};
    m.energy_tally = true;
    Simulation s(m, 1);
    s.add_particle(0, R, {-R - 2 * v0 * m.dt_s, 0, 0}, {v0, 0, 0});
    s.add_particle(0, R, {R + 2 * v0 * m.dt_s, 0, 0}, {-v0, 0, 0});
    const double ke0 = kinetic(s);
    s.run(static_cast<std::int64_t>(3 * t_c / m.dt_s));
    ASSERT_EQ(s.report().pair_contacts, 0) << "the spheres must have separated";
    const double lost = ke0 - kinetic(s);
    const EnergyLedger& E = s.state().energy;
    EXPECT_GT(lost, 0.5 * ke0) << "e = 0.5 dissipates 3/4 of the energy";
    EXPECT_NEAR(E.dissipated_J(), lost, 1e-3 * lost) << normal;
    EXPECT_NEAR(E.pair_normal_J, E.dissipated_J(), 1e-12 * lost) << "head-on: normal damping only";
    std::printf("head-on %s: dissipated / KE lost - 1 = %.2e\n", normal, E.dissipated_J() / lost - 1);
  }
}

// A sphere sliding with backspin w0 = -5/2 v0 / R: friction stops translation
// and spin together at t = v0 / (mu g), so it comes to rest and all its kinetic
// energy, 1/2 m v0^2 + 1/2 I w0^2 = 7/2 (1/2 m v0^2), is dissipated, by sliding
// (tangential) work mu m g x slip distance, the contact point travelling
// 7/2 x the centre's v0^2 / (2 mu g).  Bounds: 1e-3 on the total (the
// tangential spring and the small normal oscillation left take ~1e-4), 1 % on
// the slip work against mu m g x slip (the normal force carries the damped
// oscillation of the initial placement).
TEST(Dissipation, SphereSlidingToRestOnPlane) {
  Interaction in;
  in.friction = 0.3;
  in.restitution = 0.5;
  const double R = 0.01, v0 = 0.5, mass = sphere_mass(2500, R), mu = 0.3, g = 9.81;
  Simulation s = sphere_on_plane(in, "none", R, {v0, 0, 0}, {0, -2.5 * v0 / R, 0}, 2e-5);
  const double e0 = kinetic(s) + s.energies().gravitational_J + s.energies().elastic_J;
  const double t_stop = v0 / (mu * g);
  double slip = 0;
  const auto& P = s.state().particles;
  for (int k = 0; k < static_cast<int>(1.5 * t_stop / s.model().dt_s); ++k) {
    s.step();
    const Vec3 vc = P.v[0] - cross(R * P.omega[0], Vec3{0, 0, 1});  // contact-point velocity
    slip += std::hypot(vc.x, vc.y) * s.model().dt_s;
  }
  const Energies e = s.energies();
  const EnergyLedger& E = s.state().energy;
  const double ke0 = 3.5 * 0.5 * mass * v0 * v0;
  EXPECT_LT(kinetic(s), 1e-4 * ke0) << "at rest";
  EXPECT_NEAR(slip, 3.5 * v0 * v0 / (2 * mu * g), 0.01 * slip);
  EXPECT_NEAR(E.wall_tangential_J, mu * mass * g * slip, 0.01 * ke0);
  EXPECT_NEAR(E.dissipated_J(), ke0, 1e-3 * ke0);
  EXPECT_NEAR(e.total() + E.dissipated_J(), e0, 1e-3 * ke0) << "energy balance";
  std::printf("sliding: dissipated / KE0 - 1 = %.2e, slip work / (mu m g slip) - 1 = %.2e\n", E.dissipated_J() / ke0 - 1,
              E.wall_tangential_J / (mu * mass * g * slip) - 1);
}

// A sphere rolling without slip on a plane against CDT rolling resistance
// decelerates at (5/7) mu_r g; until it stops, the rolling moment mu_r R m g
// turning through the angle x / R dissipates mu_r m g x, the kinetic energy
// 7/10 m v^2 lost.  Bound 1 % (the fit of test_rolling: the small normal
// oscillation of the start modulates F_n).
TEST(Dissipation, RollingResistanceStopsARollingSphere) {
  Interaction in;
  in.friction = 0.5;
  in.rolling_friction = 0.05;
  in.restitution = 0.5;
  const double R = 0.01, v0 = 0.3, mass = sphere_mass(2500, R), mu_r = 0.05, g = 9.81;
  Simulation s = sphere_on_plane(in, "cdt", R, {v0, 0, 0}, {0, v0 / R, 0}, 2e-5);
  const double ke0 = kinetic(s);
  const double t_stop = v0 / (5.0 / 7.0 * mu_r * g);
  s.run(static_cast<std::int64_t>(0.9 * t_stop / s.model().dt_s));
  const auto& P = s.state().particles;
  const double x = P.x[0].x;
  const EnergyLedger& E = s.state().energy;
  const double lost = ke0 - kinetic(s);
  EXPECT_NEAR(E.wall_rolling_J, mu_r * mass * g * x, 0.01 * lost);
  EXPECT_NEAR(E.dissipated_J(), lost, 0.01 * lost);
  EXPECT_GT(E.wall_rolling_J, 0.9 * E.dissipated_J()) << "rolling without slip: the rolling moment dissipates";
  std::printf("rolling: rolling dissipation / (mu_r m g x) - 1 = %.2e, dissipated / KE lost - 1 = %.2e\n",
              E.wall_rolling_J / (mu_r * mass * g * x) - 1, E.dissipated_J() / lost - 1);
}

// A bed poured into a closed box settles: the particles' mechanical energy
// (kinetic, gravitational, elastic) lost equals the tally.  The residual is the
// integrator's own energy error over damped contacts (see the impact test) and
// the tangential springs' stiffness change with the overlap (S_t ~ sqrt(delta)
// at fixed xi, not work of any force); measured here at 6.7e-4 to 8.0e-4 of the
// dissipated energy (EPSD 9.3e-4 with its spring's stiffness change booked, -3.9e-3 before;
// the drum test below): bound 1 %.
TEST(Dissipation, SettlingBedBalances) {
  for (const char* rolling : {"none", "epsd", "cdt", "edem_standard", "edem_rvd"}) {
    Model m;
    Interaction in;
    in.friction = 0.5;
    in.restitution = 0.5;
    in.rolling_friction = 0.05;
    m.materials.add(Material{"grains", 5e6, 0.3, 1000}, in);
    m.contact.rolling = rolling;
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
    EXPECT_LT(e.kinetic_translational_J, 0.05 * E.dissipated_J()) << "settled";
    EXPECT_GT(E.pair_tangential_J, 0.05 * E.dissipated_J()) << "friction takes part";
    const double residual = e0 - e.total() - E.dissipated_J();
    EXPECT_LT(std::fabs(residual), 0.01 * E.dissipated_J()) << rolling << ": dissipated " << E.dissipated_J()
                                                           << " residual " << residual;
    std::printf("settling bed (rolling %s): residual / dissipated = %.2e\n", rolling, residual / E.dissipated_J());
  }
}

// A bed turned in a drum (a prescribed rotating cylinder) with each rolling
// law, the rolling moment's reaction on the drum on and off
// (contact.rolling_torque_on_walls).  The particles move the same either way
// (the same state hash without the tally's terms is checked in test_rolling);
// off, the drum's torque leaves the moment out, so its work on the particles
// changes, and the particle's loss is counted against its own rotation: the
// residual work - (mechanical energy gained + tally) must be the same number
// both ways (a tally that kept the wall's term would move it by the whole
// change of the work, checked to be > 1 % of the work).  The residual itself
// is the integrator's error.  It was first order (issue 10 measured drum.yaml
// at 3.6 % of its input at the default step; here +1.0 % to +2.4 % of the work,
// falling to below 0.6 of itself at half the step) while the tally did each
// force's work at the contact's own half kick; with the second half from the
// net kick (dem/forces.hpp chunk_finish) the first-order part is gone: the
// residual must be below 0.2 % of the work at 1e-5 s (measured 0.03-0.13 %),
// and at half the step below 0.6 of that or, where only the second-order rest
// of either sign is left, 0.05 % of the work (measured 0.006-0.03 %).
TEST(Dissipation, TurningDrumBalancesWithTheRollingReactionOnOrOff) {
  struct Run {
    double work, residual;
  };
  const auto run = [](const char* rolling, bool on, double dt) {
    Model m;
    Interaction in;
    in.friction = 0.5;
    in.restitution = 0.5;
    in.rolling_friction = 0.2;
    m.materials.add(Material{"grains", 5e6, 0.3, 1000}, in);
    m.contact.rolling = rolling;
    m.contact.rolling_torque_on_walls = on;
    m.gravity_m_s2 = {0, -9.81, 0};
    m.domain.lo = {-0.03, -0.03, -0.01};
    m.domain.hi = {0.03, 0.03, 0.01};
    m.domain.periodic = {false, false, true};
    Wall drum = Wall::cylinder("drum", {0, 0, 0}, {0, 0, 1}, 0.025, true, 0);
    drum.motion.kind = WallMotion::Kind::rotate;
    drum.motion.axis = {0, 0, 1};
    drum.motion.omega_rad_s = 4.0;
    m.walls.push_back(drum);
    m.dt_s = dt;
    m.max_radius_m = 0.0015;
    m.energy_tally = true;
    Simulation s(m, 5);
    Fill f;
    f.region = Region::box({-0.015, -0.02, -0.01}, {0.015, 0.0, 0.01});
    f.count = 200;
    f.size.kind = SizeDistribution::Kind::fixed;
    f.size.diameter_m = 0.003;
    s.fill(f);
    s.refresh_forces();
    const double e0 = s.energies().total();
    s.run(static_cast<std::int64_t>(0.2 / dt + 0.5));
    const EnergyLedger& E = s.state().energy;
    EXPECT_GT(E.wall_rolling_J, 0.0) << rolling;
    const double work = E.wall_work_J[0];
    return Run{work, work - (s.energies().total() - e0) - E.dissipated_J()};
  };
  for (const char* rolling : {"cdt", "edem_standard", "edem_rvd", "epsd"}) {
    const Run a = run(rolling, true, 1e-5), b = run(rolling, false, 1e-5), half = run(rolling, true, 5e-6);
    std::printf("drum, %s: work %.4e J (reaction off: %.4e), residual / work %+.3e (off %+.3e; half the step %+.3e)\n", rolling,
                a.work, b.work, a.residual / a.work, b.residual / b.work, half.residual / half.work);
    EXPECT_GT(std::fabs(b.work - a.work), 0.01 * a.work) << rolling << ": the choice changes the drum's work";
    EXPECT_NEAR(b.residual, a.residual, 1e-3 * std::fabs(b.work - a.work)) << rolling;
    // EPSD's spring energy M^2 / (2 k_r) also changes with k_r ~ S_n at a fixed moment,
    // without any work: the tally books it against the step before's stiffness (law.hpp,
    // rolling.hpp stiffness_drop).  Without it EPSD's residual was -2.58 % of the work at
    // 1e-5 s and -2.69 % at 5e-6 s, constant in the step (a rate dS/d delta times the step
    // instead made this drum converge but put the settling bed 6.6 times its dissipation
    // wrong: near touch and break delta changes by more than itself in a step).  With it:
    // +0.30 % and +0.084 %, second order (a ratio of 3.6), but at 1e-5 s 0.2 % above the other
    // laws, a share not yet located: EPSD's bound there is 0.5 %, the for a balance at
    // the default step, which the constant -2.6 % fails five times over.
    EXPECT_LT(std::fabs(a.residual), (std::string(rolling) == "epsd" ? 5e-3 : 2e-3) * a.work) << rolling;
    EXPECT_LT(std::fabs(half.residual), std::max(0.6 * std::fabs(a.residual), 5e-4 * half.work))
        << rolling << ": it shrinks with the step, to the second-order rest";
  }
}

// ---------------------------------------------------------------------------
// The full balance of a motor-driven run, through the CLI-level runner: the
// demo drum (400 beads poured at t = 0, settling while the drum starts) turned
// by a small induction motor (equivalent circuit, ~0.1 J drawn) started
// direct-on-line from rest through the Bullet train (gearbox 50:1 with
// losses, compliant coupling, bearing friction).  summary.json's
// energy_balance: electrical energy in = motor losses + gear + bearing +
// coupling + coupling lag + drive-train kinetic energy + coupling spring +
// contact dissipation + the particles' kinetic, potential and elastic change,
// within 1 % (measured -4.7e-4: the motor's electrical energy, a left-point sum
// over the sub-steps against the train's mid-step powers, is first order).  The
// DEM side alone, work of the drum on the particles = their energy change +
// dissipation, within 4 % of the dissipation (measured 0.36 %; 2.3 % with the
// tally's own-kick estimate before).
#include <yaml-cpp/yaml.h>

#include <filesystem>

#include "app/runner.hpp"
#include "app/scenario.hpp"
#include "io/run_output.hpp"

TEST(EnergyBalance, InductionMotorDrivenDrumClosesWithinOnePercent) {
  const std::string file = std::string(AUGUR_SOURCE_DIR) + "/scenarios/drum.yaml";
  const std::vector<std::string> sets = {
      "time.end_s=0.4", "fill[0].count=400", "output.snapshot_interval_s=0", "output.series_interval_s=0.002",
      "output.energy_balance=true",
      "machine.drive={type: induction, start_s: 0.0, circuit: {poles: 4, frequency_Hz: 50, voltage_V: 10, Rs_ohm: 20, "
      "Rr_ohm: 20, Lls_H: 0.05, Llr_H: 0.05, Lm_H: 1, rotor_inertia_kg_m2: 2.0e-6}, starter: {type: direct, start_s: 0.0}}"};
  const augur::app::Scenario sc = augur::app::load_scenario(file, sets);
  const auto dir = std::filesystem::temp_directory_path() / ("augur_test_energy_" + std::to_string(::getpid()));
  augur::app::RunOptions opt;
  opt.progress = false;
  opt.threads = 1;
  opt.out_dir = dir.string();
  ASSERT_EQ(augur::app::run_scenario(sc, opt), 0);
  const YAML::Node b = YAML::LoadFile((dir / "summary.json").string())["energy_balance"];
  const YAML::Node shaft = YAML::LoadFile((dir / "summary.json").string())["machine"];
  const augur::io::SeriesTable t = augur::io::read_series_csv(dir / "series.csv");
  std::filesystem::remove_all(dir);
  ASSERT_TRUE(b.IsMap());
  const double in = b["total_in_J"].as<double>(), residual = b["residual_J"].as<double>();
  const YAML::Node out = b["out_J"];
  const double dem = out["contact_normal_damping_J"].as<double>() + out["contact_tangential_J"].as<double>() +
                     out["contact_rolling_J"].as<double>();
  EXPECT_NEAR(shaft["shaft_speed_rpm"].as<double>(), 30, 0.5) << "the motor has started the drum";
  EXPECT_GT(out["drive_train_kinetic_change_J"].as<double>(), 0.1 * in);
  EXPECT_GT(out["motor_loss_J"].as<double>(), 0.1 * in);
  EXPECT_GT(dem, 0.02 * in) << "the contacts take a part the bound resolves";
  EXPECT_LT(std::fabs(residual), 0.01 * in) << "in " << in << " residual " << residual;
  // the documented definition: the residual over the larger of the input and the dissipation (the loss terms)
  double dissipated = 0;
  for (const auto& kv : out) {
    const std::string k = kv.first.as<std::string>();
    if (k.starts_with("contact_") || k.ends_with("loss_J")) dissipated += kv.second.as<double>();
  }
  const double scale = std::max(std::fabs(in), std::fabs(dissipated));
  EXPECT_NEAR(b["relative_residual"].as<double>(), residual / scale, 1e-12);
  // the DEM side alone, from the series
  auto change = [&](const char* name) {
    const std::size_t i = t.column(name);
    EXPECT_LT(i, t.names.size()) << name;
    return i < t.names.size() ? t.rows.back()[i] - t.rows.front()[i] : 0.0;
  };
  const double work_in = -change("dem_work_on_shaft_J");
  const double dE = change("kinetic_energy_J") + change("rotational_energy_J") + change("potential_energy_J") +
                    change("elastic_energy_J");
  const double D = change("dissipated_J");
  EXPECT_NEAR(D, dem, 1e-12 * D);
  EXPECT_NEAR(work_in, change("wall.drum.work_J"), 0.01 * std::fabs(work_in)) << "coupling and DEM count the same work";
  EXPECT_LT(std::fabs(work_in - dE - D), 0.04 * D) << "work in " << work_in << " dE " << dE << " dissipated " << D;
  std::printf("energy balance: in %.6g J, residual %.3g (%.2e); DEM side residual %.3g of dissipation %.4g J\n", in,
              residual, residual / in, (work_in - dE - D) / D, D);
}

// The same balance with every drive-train part on (machine/parts.hpp): a Stribeck seal on the
// drum's shaft and one on the motor, a load-dependent bearing loaded by the bed through the
// exchange, linear + quadratic drag on both shafts, and a gear backlash in the torsional
// coupling; then the backlash in a rigid coupling (its plastic impacts take energy).  Each
// part's loss is a term of summary.json's energy_balance (out_J: NAME.loss_J), and the balance
// closes within 1 % (measured 1.3e-5 of the input; the drive train alone closes to 1e-7 of
// it).  Before the tally's net-kick half it was 4.7e-4: two first-order errors, each ~5e-4
// of the input, the DEM side's and the motor's (its electrical energy is a left-point sum
// over the sub-steps against the train's mid-step powers), which cancelled in the test
// above and not here.
TEST(EnergyBalance, EveryDriveTrainPartOnClosesWithinOnePercent) {
  const std::string file = std::string(AUGUR_SOURCE_DIR) + "/scenarios/drum.yaml";
  const std::vector<std::string> base = {
      "time.end_s=0.4", "fill[0].count=400", "output.snapshot_interval_s=0", "output.series_interval_s=0.002",
      "output.energy_balance=true",
      "machine.drive={type: induction, start_s: 0.0, circuit: {poles: 4, frequency_Hz: 50, voltage_V: 10, Rs_ohm: 20, "
      "Rr_ohm: 20, Lls_H: 0.05, Llr_H: 0.05, Lm_H: 1, rotor_inertia_kg_m2: 2.0e-6}, starter: {type: direct, start_s: 0.0}, "
      "seal: {coulomb_Nm: 2.0e-5, breakaway_Nm: 4.0e-5, stribeck_speed_rad_s: 2}, drag: {linear_Nm_s: 2.0e-8, quadratic_Nm_s2: 1.0e-10}}",
      "machine.shaft.seal={coulomb_Nm: 0.003, breakaway_Nm: 0.006, stribeck_speed_rad_s: 0.3, viscous_Nm_s: 1.0e-4}",
      "machine.shaft.load_bearing={friction_coefficient: 0.05, bore_diameter_m: 0.02}",
      "machine.shaft.drag={linear_Nm_s: 2.0e-4, quadratic_Nm_s2: 1.0e-4}"};
  const std::vector<std::string> parts = {"shaft.seal.loss_J", "shaft.load_bearing.loss_J", "shaft.drag.loss_J",
                                          "coupling.backlash.loss_J", "drive.seal.loss_J", "drive.drag.loss_J"};
  for (const char* coupling : {"{stiffness_Nm_rad: 20, damping_Nm_s_rad: 0.1, interval_steps: 10, backlash: {play_rad: 0.05}}",
                               "{type: rigid, interval_steps: 10, backlash: {play_rad: 0.05}}"}) {
    std::vector<std::string> sets = base;
    sets.push_back(std::string("machine.coupling=") + coupling);
    const augur::app::Scenario sc = augur::app::load_scenario(file, sets);
    ASSERT_EQ(sc.machine->train.parts.size(), 6u);
    const bool rigid = !sc.machine->train.coupling.compliant;
    const auto dir = std::filesystem::temp_directory_path() / ("augur_test_energy_parts_" + std::to_string(::getpid()));
    augur::app::RunOptions opt;
    opt.progress = false;
    opt.threads = 1;
    opt.out_dir = dir.string();
    opt.overwrite = true;
    ASSERT_EQ(augur::app::run_scenario(sc, opt), 0);
    const YAML::Node summary = YAML::LoadFile((dir / "summary.json").string());
    std::filesystem::remove_all(dir);
    const YAML::Node b = summary["energy_balance"], out = b["out_J"];
    const double in = b["total_in_J"].as<double>(), residual = b["residual_J"].as<double>();
    EXPECT_NEAR(summary["machine"]["shaft_speed_rpm"].as<double>(), 30, 0.5) << "the motor has started the drum";
    double taken = 0;
    for (const std::string& p : parts) {
      ASSERT_TRUE(out[p].IsDefined()) << p;
      const double v = out[p].as<double>();
      if (p == "coupling.backlash.loss_J" && !rigid)
        EXPECT_EQ(v, 0.0) << "torsional: the impact's loss is the coupling damper's";
      else
        EXPECT_GT(v, 0.0) << p << (rigid ? " (rigid)" : " (torsional)");
      taken += v;
    }
    EXPECT_GT(taken, 0.05 * in) << "the parts take a share the balance resolves";
    EXPECT_LT(std::fabs(residual), 0.01 * in) << "in " << in << " residual " << residual;
    std::printf("energy balance, every part on (%s coupling): in %.6g J, parts %.4g J, residual %.3g (%.2e)\n",
                rigid ? "rigid" : "torsional", in, taken, residual, residual / in);
  }
}

#include "app/case.hpp"

// Issue 10 item 2: the screw conveyor's energy balance converges with the step.
// screw_startup_dol (coupled drive, rolling cdt, inlet and outlet) to 0.6 s: the
// fill settles, the motor starts at 0.15 s.  The DEM side's residual (the shaft's
// work and the inserted particles' energy against the contact dissipation, the
// particles' energy change and what the outlet took, from the series) must be
// below 0.5 % of the DEM's input at the default step (the goal) and
// shrink when the step halves: to 0.6 of itself, or, once the first-order part
// is gone, below 0.05 %.  Two causes were found and mended
// (docs/validation/energy_balance.md): a second contact that appeared with a
// finite overlap at each shallow crease of the triangulated trough made energy,
// a constant that hid the first-order error (2.5 s: -0.43 % / -0.9 % / -1.45 % of
// the input at Rayleigh fractions 0.2 / 0.1 / 0.05); with the smooth-angle rule
// the residual was +9.5 % / +4.4 %, the contact tally's error: it did each
// dissipative force's work at the contact's own half kick instead of the
// particle's net one.  Now (2.5 s): +0.19 % / +0.034 % / +0.005 %.
TEST(EnergyBalance, ScrewResidualConvergesWithTheStep) {
  const std::string file = std::string(AUGUR_SOURCE_DIR) + "/scenarios/screw_startup_dol.yaml";
  double rel[2] = {0, 0};
  for (const int half : {0, 1}) {
    augur::app::Case c = augur::app::Case::load(
        file, {"time.end_s=0.6", "output.snapshot_interval_s=0", half ? "time.rayleigh_fraction=0.1" : "time.rayleigh_fraction=0.2"});
    augur::app::RunControl rc;
    rc.threads = 1;
    rc.log = nullptr;
    const augur::app::Result r = augur::app::run(c, rc);
    ASSERT_EQ(r.status(), augur::app::RunStatus::completed);
    auto change = [&](const char* name) {
      const std::vector<double>& v = r.series[name];
      return v.back() - v.front();
    };
    const double in = -change("dem_work_on_shaft_J") + change("particle_energy_inserted_J");
    const double out = change("kinetic_energy_J") + change("rotational_energy_J") + change("potential_energy_J") +
                       change("elastic_energy_J") + change("dissipated_J") + change("particle_energy_discharged_J");
    rel[half] = (in - out) / in;
    std::printf("screw_startup_dol to 0.6 s, Rayleigh fraction %.1f: DEM input %.4f J, residual %+.3f %% of it\n",
                half ? 0.1 : 0.2, in, 100 * rel[half]);
    EXPECT_GT(in, 1.0) << "the screw has turned and the inlet fed";
  }
  EXPECT_LT(std::fabs(rel[0]), 0.005) << "below 0.5 % of the DEM's input at the default step";
  EXPECT_LT(std::fabs(rel[1]), std::max(0.6 * std::fabs(rel[0]), 5e-4)) << "it shrinks with the step";
}
