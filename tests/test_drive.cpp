// Drive-train component models (machine/): induction motor against the Modelica Buildings
// presets, nameplate fit, starters, DC motor, gearbox, friction, coupling, protection.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <string>

#include "machine/drive.hpp"
#include "verification_helpers.hpp"

using namespace augur::machine;
using augur::dem::testing::read_reference_csv;

namespace {

InductionMotorCircuit preset(const std::string& record) {
  const auto csv = read_reference_csv("induction_motor_preset_parameters_modelica_buildings.csv");
  for (std::size_t r = 0; r < csv.rows.size(); ++r)
    if (csv.str(r, "record") == record)
      return circuit_from_total_inductances(static_cast<int>(csv.num(r, "poles")), csv.num(r, "J_kg_m2"),
                                            csv.num(r, "Ls_H"), csv.num(r, "Lr_H"), csv.num(r, "Lm_H"),
                                            csv.num(r, "Rs_ohm"), csv.num(r, "Rr_ohm"), csv.num(r, "f_Hz"),
                                            csv.num(r, "V_line_V"), csv.num(r, "nominal_P_W(assumed from name)"));
  throw std::runtime_error("no preset " + record);
}

double rel(double a, double b) { return std::abs(a / b - 1); }

template <class F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const DriveError& e) {
    return e.what();
  }
  return "(no DriveError)";
}

}  // namespace

// ------------------------------------------------------------ induction motor --

TEST(InductionMotor, PresetTorqueAndCurrentCurvesWithinOnePercent) {
  const auto csv = read_reference_csv("induction_motor_preset_torque_speed_curves.csv");
  for (const std::string rec : {"IM_5HP_400V_50Hz", "IM_5HP_460V_60Hz", "IM_10HP_400V_50Hz"}) {
    const InductionMotorCircuit m = preset(rec);
    double worst_T = 0, worst_I = 0;
    int n = 0;
    for (std::size_t r = 0; r < csv.rows.size(); ++r) {
      if (csv.str(r, "record") != rec) continue;
      const double omega = rpm_to_rad_s(csv.num(r, "speed_rpm"));
      const InductionOperatingPoint op = induction_operating_point(m, rated_supply(m), omega);
      const double T_ref = csv.num(r, "torque_equiv_circuit_Nm");
      if (T_ref == 0) {
        EXPECT_NEAR(op.torque_Nm, 0, 1e-9);
      } else {
        worst_T = std::max(worst_T, rel(op.torque_Nm, T_ref));
      }
      if (!csv.str(r, "stator_current_A").empty())
        worst_I = std::max(worst_I, rel(op.current_A, csv.num(r, "stator_current_A")));
      ++n;
    }
    std::printf("%s: %d points, max torque error %.2e, max current error %.2e\n", rec.c_str(), n, worst_T, worst_I);
    EXPECT_GT(n, 20);
    EXPECT_LT(worst_T, 0.01) << rec;
    EXPECT_LT(worst_I, 0.01) << rec;
  }
}

TEST(InductionMotor, PresetComputedCharacteristicsWithinOnePercent) {
  const auto csv = read_reference_csv("induction_motor_preset_computed_characteristics.csv");
  for (std::size_t r = 0; r < csv.rows.size(); ++r) {
    const std::string rec = csv.str(r, "record");
    const InductionCharacteristics c = induction_characteristics(preset(rec));
    const double errs[] = {
        rel(c.sync_speed_rpm, csv.num(r, "sync_speed_rpm")),
        rel(c.rated_slip, csv.num(r, "rated_slip (P_shaft=nominal, no mech loss)")),
        rel(c.rated_speed_rpm, csv.num(r, "rated_speed_rpm")),
        rel(c.rated_torque_Nm, csv.num(r, "rated_torque_Nm")),
        rel(c.locked_rotor_torque_Nm, csv.num(r, "locked_rotor_torque_Nm")),
        rel(c.locked_rotor_torque_Nm / c.rated_torque_Nm, csv.num(r, "T_LR/T_N")),
        rel(c.breakdown_torque_Nm, csv.num(r, "breakdown_torque_Nm")),
        rel(c.breakdown_torque_Nm / c.rated_torque_Nm, csv.num(r, "T_b/T_N")),
        rel(c.breakdown_slip, csv.num(r, "breakdown_slip")),
        rel(c.locked_rotor_current_A, csv.num(r, "locked_rotor_current_A")),
        rel(c.rated_current_A, csv.num(r, "rated_current_A")),
        rel(c.locked_rotor_current_A / c.rated_current_A, csv.num(r, "I_LR/I_N")),
    };
    double worst = 0;
    for (double e : errs) {
      EXPECT_LT(e, 0.01) << rec;
      worst = std::max(worst, e);
    }
    std::printf("%s: s_N %.4f T_N %.2f T_LR %.2f T_b %.2f s_b %.4f I_LR %.2f I_N %.2f; max error %.2e\n", rec.c_str(),
                c.rated_slip, c.rated_torque_Nm, c.locked_rotor_torque_Nm, c.breakdown_torque_Nm, c.breakdown_slip,
                c.locked_rotor_current_A, c.rated_current_A, worst);
  }
}

TEST(InductionMotor, PowerBalanceClosesAtEverySlip) {
  InductionMotorCircuit m = preset("IM_5HP_400V_50Hz");
  m.R_fe_ohm = 800;  // with core loss too
  for (double s : {-0.5, -0.05, 0.0, 1e-4, 0.04, 0.36, 1.0, 1.5}) {
    const InductionOperatingPoint op = induction_at_slip(m, rated_supply(m), s);
    const double sum = op.P_stator_copper_W + op.P_core_W + op.P_rotor_copper_W + op.P_mechanical_W;
    EXPECT_NEAR(op.P_electrical_W, sum, 1e-9 * std::abs(op.P_electrical_W) + 1e-9) << "s = " << s;
    EXPECT_NEAR(op.P_rotor_copper_W, s * op.P_airgap_W, 1e-9 * std::abs(op.P_airgap_W) + 1e-12);
    EXPECT_GE(op.P_stator_copper_W, 0);
    EXPECT_GE(op.P_rotor_copper_W, 0);
  }
  // generating below zero slip: torque and power reversed
  const InductionOperatingPoint gen = induction_at_slip(m, rated_supply(m), -0.03);
  EXPECT_LT(gen.torque_Nm, 0);
  EXPECT_LT(gen.P_electrical_W, 0);
  // the Thevenin breakdown is the maximum of the curve
  const InductionMotorCircuit m0 = preset("IM_5HP_400V_50Hz");
  const Breakdown b = induction_breakdown(m0, rated_supply(m0));
  for (double ds : {-1e-3, 1e-3})
    EXPECT_LT(induction_at_slip(m0, rated_supply(m0), b.slip + ds).torque_Nm, b.torque_Nm);
  EXPECT_NEAR(induction_at_slip(m0, rated_supply(m0), b.slip).torque_Nm, b.torque_Nm, 1e-9 * b.torque_Nm);
}

// ------------------------------------------------------------------- nameplate --

namespace {
InductionNameplate nameplate_5hp() {
  InductionNameplate np;  // the 5 hp preset's figures (computed-characteristics CSV)
  np.P_rated_W = 3730;
  np.V_line_V = 400;
  np.f_Hz = 50;
  np.poles = 4;
  np.n_rated_rpm = 1500 * (1 - 0.0393);
  np.breakdown_torque_ratio = 3.715;
  np.locked_rotor_torque_ratio = 2.609;
  np.I_rated_A = 7.39;
  np.J_rotor_kg_m2 = 0.0131;
  return np;
}
}  // namespace

TEST(Nameplate, FitReproducesThe5hpPresetNameplate) {
  const InductionNameplate np = nameplate_5hp();
  const NameplateFit fit = fit_induction_nameplate(np);
  std::printf("fit: %d iterations, max residual %.2e\n", fit.iterations, fit.max_relative_residual);
  EXPECT_LT(fit.max_relative_residual, 1e-6);
  const InductionCharacteristics c = induction_characteristics(fit.circuit);
  const double T_N = np.P_rated_W / rpm_to_rad_s(np.n_rated_rpm);
  EXPECT_LT(rel(c.rated_speed_rpm, np.n_rated_rpm), 0.01);
  EXPECT_LT(rel(c.rated_torque_Nm, T_N), 0.01);
  EXPECT_LT(rel(c.breakdown_torque_Nm / c.rated_torque_Nm, np.breakdown_torque_ratio), 0.01);
  EXPECT_LT(rel(c.locked_rotor_torque_Nm / c.rated_torque_Nm, np.locked_rotor_torque_ratio), 0.01);
  EXPECT_LT(rel(c.rated_current_A, np.I_rated_A), 0.01);
  EXPECT_EQ(fit.circuit.J_rotor_kg_m2, 0.0131);
  // the circuit it finds is the preset's own (the figures are rounded to 3-4 digits)
  const InductionMotorCircuit ref = preset("IM_5HP_400V_50Hz");
  std::printf("fit vs preset: Rs %.4f/%.4f Rr %.4f/%.4f Lls %.5f/%.5f Lm %.4f/%.4f\n", fit.circuit.Rs_ohm, ref.Rs_ohm,
              fit.circuit.Rr_ohm, ref.Rr_ohm, fit.circuit.Lls_H, ref.Lls_H, fit.circuit.Lm_H, ref.Lm_H);
  EXPECT_LT(rel(fit.circuit.Rs_ohm, ref.Rs_ohm), 0.03);
  EXPECT_LT(rel(fit.circuit.Rr_ohm, ref.Rr_ohm), 0.03);
  EXPECT_LT(rel(fit.circuit.Lls_H, ref.Lls_H), 0.03);
  EXPECT_LT(rel(fit.circuit.Lm_H, ref.Lm_H), 0.03);
  // and so the whole curve
  const auto csv = read_reference_csv("induction_motor_preset_torque_speed_curves.csv");
  double worst = 0;
  for (std::size_t r = 0; r < csv.rows.size(); ++r) {
    if (csv.str(r, "record") != "IM_5HP_400V_50Hz" || csv.num(r, "torque_equiv_circuit_Nm") == 0) continue;
    const auto op = induction_operating_point(fit.circuit, rated_supply(fit.circuit), rpm_to_rad_s(csv.num(r, "speed_rpm")));
    worst = std::max(worst, rel(op.torque_Nm, csv.num(r, "torque_equiv_circuit_Nm")));
  }
  std::printf("fitted circuit vs preset torque curve: max error %.2e\n", worst);
  EXPECT_LT(worst, 0.02);
}

TEST(Nameplate, FitReproducesEveryPresetFromItsComputedFigures) {
  const auto csv = read_reference_csv("induction_motor_preset_computed_characteristics.csv");
  const auto par = read_reference_csv("induction_motor_preset_parameters_modelica_buildings.csv");
  for (std::size_t r = 0; r < csv.rows.size(); ++r) {
    InductionNameplate np;
    np.P_rated_W = par.num(r, "nominal_P_W(assumed from name)");
    np.V_line_V = par.num(r, "V_line_V");
    np.f_Hz = par.num(r, "f_Hz");
    np.poles = static_cast<int>(par.num(r, "poles"));
    np.n_rated_rpm = csv.num(r, "rated_speed_rpm");
    np.breakdown_torque_ratio = csv.num(r, "T_b/T_N");
    np.locked_rotor_torque_ratio = csv.num(r, "T_LR/T_N");
    np.I_rated_A = csv.num(r, "rated_current_A");
    np.locked_rotor_current_ratio = csv.num(r, "I_LR/I_N");  // over-determined: least squares
    np.tolerance = 5e-3;  // the CSV figures carry 3-4 digits
    const NameplateFit fit = fit_induction_nameplate(np);
    const InductionCharacteristics c = induction_characteristics(fit.circuit);
    std::printf("%s: fit residual %.2e; T_b %.2f (%.2f), T_LR %.2f (%.2f), I_LR %.2f (%.2f), s_b %.4f (%.4f)\n",
                csv.str(r, "record").c_str(), fit.max_relative_residual, c.breakdown_torque_Nm,
                csv.num(r, "breakdown_torque_Nm"), c.locked_rotor_torque_Nm, csv.num(r, "locked_rotor_torque_Nm"),
                c.locked_rotor_current_A, csv.num(r, "locked_rotor_current_A"), c.breakdown_slip,
                csv.num(r, "breakdown_slip"));
    EXPECT_LT(rel(c.breakdown_torque_Nm, csv.num(r, "breakdown_torque_Nm")), 0.01);
    EXPECT_LT(rel(c.locked_rotor_torque_Nm, csv.num(r, "locked_rotor_torque_Nm")), 0.01);
    EXPECT_LT(rel(c.locked_rotor_current_A, csv.num(r, "locked_rotor_current_A")), 0.01);
    EXPECT_LT(rel(c.rated_current_A, csv.num(r, "rated_current_A")), 0.01);
    EXPECT_LT(rel(c.breakdown_slip, csv.num(r, "breakdown_slip")), 0.01);
  }
}

TEST(Nameplate, CatalogueMotorNeedsTheDeepBarRotor) {
  // typical IEC 7.5 kW 4-pole catalogue figures: T_LR/T_N 2.3 near T_b/T_N 2.8 at 3 % slip and
  // I_LR/I_N 7 -- out of reach of a single cage (its best fit misses by ~8 %)
  InductionNameplate np;
  np.P_rated_W = 7500;
  np.V_line_V = 400;
  np.f_Hz = 50;
  np.poles = 4;
  np.n_rated_rpm = 1455;
  np.breakdown_torque_ratio = 2.8;
  np.locked_rotor_torque_ratio = 2.3;
  np.efficiency = 0.895;
  np.power_factor = 0.83;
  np.locked_rotor_current_ratio = 7.0;
  np.J_rotor_kg_m2 = 0.03;
  InductionNameplate single = np;
  single.allow_deep_bar = false;
  EXPECT_NE(message_of([&] { fit_induction_nameplate(single); }).find("no single-cage equivalent circuit"), std::string::npos);
  const NameplateFit fit = fit_induction_nameplate(np);
  EXPECT_TRUE(fit.deep_bar);
  EXPECT_LT(fit.max_relative_residual, 1e-6);
  const InductionCharacteristics c = induction_characteristics(fit.circuit);
  std::printf("7.5 kW deep bar: alpha %.2f beta %.2f; T_b/T_N %.3f T_LR/T_N %.3f I_LR/I_N %.3f eta %.3f pf %.3f s_b %.3f\n",
              fit.circuit.deep_bar_factor, fit.circuit.deep_bar_reactance_factor,
              c.breakdown_torque_Nm / c.rated_torque_Nm, c.locked_rotor_torque_Nm / c.rated_torque_Nm,
              c.locked_rotor_current_A / c.rated_current_A, c.rated_efficiency, c.rated_power_factor, c.breakdown_slip);
  EXPECT_LT(rel(c.rated_speed_rpm, 1455), 0.01);
  EXPECT_LT(rel(c.breakdown_torque_Nm / c.rated_torque_Nm, 2.8), 0.01);
  EXPECT_LT(rel(c.locked_rotor_torque_Nm / c.rated_torque_Nm, 2.3), 0.01);
  EXPECT_LT(rel(c.locked_rotor_current_A / c.rated_current_A, 7.0), 0.01);
  EXPECT_LT(rel(c.rated_efficiency, 0.895), 0.01);
  EXPECT_LT(rel(c.rated_power_factor, 0.83), 0.01);
  // the power balance still closes with slip-dependent rotor parameters
  for (double s : {0.03, 0.2, 0.7, 1.0}) {
    const auto op = induction_at_slip(fit.circuit, rated_supply(fit.circuit), s);
    EXPECT_NEAR(op.P_electrical_W, op.P_stator_copper_W + op.P_core_W + op.P_rotor_copper_W + op.P_mechanical_W,
                1e-9 * op.P_electrical_W);
  }
}

TEST(Nameplate, FitWithEfficiencyAndPowerFactorAddsCoreLoss) {
  InductionNameplate np = nameplate_5hp();
  // a real nameplate: efficiency below the copper-only circuit's, so R_fe absorbs the rest
  const InductionCharacteristics c0 = induction_characteristics(preset("IM_5HP_400V_50Hz"));
  np.I_rated_A = 0;
  np.efficiency = c0.rated_efficiency - 0.02;
  np.power_factor = c0.rated_power_factor;
  const NameplateFit fit = fit_induction_nameplate(np);
  EXPECT_LT(fit.max_relative_residual, 1e-6);
  EXPECT_TRUE(std::isfinite(fit.circuit.R_fe_ohm));
  const InductionCharacteristics c = induction_characteristics(fit.circuit);
  EXPECT_LT(rel(c.rated_efficiency, np.efficiency), 0.01);
  EXPECT_LT(rel(c.rated_power_factor, np.power_factor), 0.01);
  EXPECT_LT(rel(c.breakdown_torque_Nm / c.rated_torque_Nm, np.breakdown_torque_ratio), 0.01);
}

TEST(Nameplate, RefusesInconsistentData) {
  auto with = [](auto change) {
    InductionNameplate np = nameplate_5hp();
    change(np);
    return message_of([&] { fit_induction_nameplate(np); });
  };
  const std::string below = with([](InductionNameplate& np) { np.breakdown_torque_ratio = 0.9; });
  EXPECT_NE(below.find("breakdown torque below rated torque"), std::string::npos) << below;
  const std::string sync = with([](InductionNameplate& np) { np.n_rated_rpm = 1520; });
  EXPECT_NE(sync.find("synchronous speed 1500 rpm"), std::string::npos) << sync;
  const std::string lr = with([](InductionNameplate& np) { np.locked_rotor_torque_ratio = 4; });
  EXPECT_NE(lr.find("locked_rotor_torque_ratio = 4"), std::string::npos) << lr;
  const std::string cur = with([](InductionNameplate& np) { np.I_rated_A = 5; });
  EXPECT_NE(cur.find("efficiency x power factor would exceed 1"), std::string::npos) << cur;
  const std::string eff = with([](InductionNameplate& np) {
    np.I_rated_A = 0;
    np.efficiency = 0.97;
    np.power_factor = 0.8;
  });
  EXPECT_NE(eff.find("rotor copper loss"), std::string::npos) << eff;
  const std::string none = with([](InductionNameplate& np) { np.I_rated_A = 0; });
  EXPECT_NE(none.find("give the rated current or the power factor"), std::string::npos) << none;
  const std::string poles = with([](InductionNameplate& np) { np.poles = 3; });
  EXPECT_NE(poles.find("poles = 3"), std::string::npos) << poles;
  // in range one by one but not together: the fit reports its residual table
  const std::string fit = with([](InductionNameplate& np) {
    np.n_rated_rpm = 1497;  // tiny rated slip ...
    np.locked_rotor_torque_ratio = 3.6;  // ... with T_LR almost at T_b
    np.locked_rotor_current_ratio = 3;
  });
  EXPECT_NE(fit.find("no single-cage or deep-bar equivalent circuit"), std::string::npos) << fit;
  std::printf("example messages:\n  %s\n  %s\n  %s\n", below.c_str(), sync.c_str(), fit.c_str());
}

// -------------------------------------------------------------------- starters --

TEST(Starter, StarDeltaThirdsTorqueAndLineCurrent) {
  const InductionMotorCircuit m = preset("IM_5HP_400V_50Hz");
  for (double n : {0.0, 500.0, 1000.0, 1400.0}) {
    const double w = rpm_to_rad_s(n);
    const auto delta = induction_operating_point(m, Supply{400, 50, false}, w);
    const auto star = induction_operating_point(m, Supply{400, 50, true}, w);
    EXPECT_NEAR(star.torque_Nm / delta.torque_Nm, 1.0 / 3, 1e-12);
    EXPECT_NEAR(star.current_A / delta.current_A, 1.0 / 3, 1e-12);
    EXPECT_NEAR(star.P_electrical_W / delta.P_electrical_W, 1.0 / 3, 1e-12);
  }
  StarDelta sd;
  sd.switch_speed_rad_s = rpm_to_rad_s(1350);
  sd.switch_time_s = 10;
  sd.dead_time_s = 0.05;
  Starter st = sd;
  StarterState s;
  validate(st);
  EXPECT_TRUE(starter_supply(st, s, 0.1, rpm_to_rad_s(1000)).star);
  EXPECT_EQ(starter_supply(st, s, 0.2, rpm_to_rad_s(1360)).V_line_V, 0);  // dead time
  EXPECT_EQ(s.t_switch_s, 0.2);
  const Supply after = starter_supply(st, s, 0.26, rpm_to_rad_s(1200));  // latched in delta
  EXPECT_FALSE(after.star);
  EXPECT_EQ(after.V_line_V, 400);
  // time switch
  StarterState s2;
  EXPECT_TRUE(starter_supply(st, s2, 9.99, 0).star);
  EXPECT_FALSE(starter_supply(st, s2, 10.0, 0).star);
  EXPECT_NE(message_of([] { validate(Starter{StarDelta{}}); }).find("give a switch-over speed or time"), std::string::npos);
}

TEST(Starter, VfdRampAndVoltsPerHertz) {
  VfdRamp v;
  v.f_start_Hz = 0;
  v.f_target_Hz = 50;
  v.ramp_time_s = 5;
  v.t_on_s = 1;
  StarterState s;
  const Starter st = v;
  validate(st);
  EXPECT_EQ(starter_supply(st, s, 0.5, 0).V_line_V, 0);
  const Supply half = starter_supply(st, s, 3.5, 0);
  EXPECT_NEAR(half.f_Hz, 25, 1e-12);
  EXPECT_NEAR(half.V_line_V, 200, 1e-12);
  EXPECT_NEAR(starter_supply(st, s, 100, 0).V_line_V, 400, 1e-12);
  // above base frequency the voltage is capped
  v.f_target_Hz = 70;
  EXPECT_NEAR(vfd_voltage_V(v, 70), 400, 1e-12);
  v.V_boost_V = 20;
  EXPECT_NEAR(vfd_voltage_V(v, 25), 210, 1e-12);
}

TEST(Starter, VoltsPerHertzKeepsBreakdownTorqueButStatorResistanceLowersIt) {
  const InductionMotorCircuit m = preset("IM_5HP_400V_50Hz");
  const double Tb = induction_breakdown(m, Supply{400, 50}).torque_Nm;
  const double Tb_half = induction_breakdown(m, Supply{200, 25}).torque_Nm;
  const double ratio = Tb_half / Tb;
  std::printf("V/f at 25 Hz: T_b %.2f of %.2f N m (ratio %.3f)\n", Tb_half, Tb, ratio);
  // Rs = 1.4 ohm against X ~ 1.8 ohm at 25 Hz: 28 % lower (the circuit gives 0.720)
  EXPECT_NEAR(ratio, 0.72, 0.02);
  // with Rs = 0 the flux, and so T_b, is exactly preserved
  InductionMotorCircuit m0 = m;
  m0.Rs_ohm = 0;
  EXPECT_NEAR(induction_breakdown(m0, Supply{200, 25}).torque_Nm / induction_breakdown(m0, Supply{400, 50}).torque_Nm,
              1.0, 1e-12);
  // and a boost restores it: T_b ∝ V² at fixed f, so 25 Hz needs 200/√ratio volts, i.e. a
  // boost of 2 (200/√ratio − 200) V on the linear V/f law (71 V here: a small motor, large Rs)
  VfdRamp v;
  v.V_boost_V = 2 * (200 / std::sqrt(ratio) - 200);
  const double Tb_boost = induction_breakdown(m, Supply{vfd_voltage_V(v, 25), 25}).torque_Nm;
  std::printf("boost %.1f V restores T_b at 25 Hz: %.2f N m\n", v.V_boost_V, Tb_boost);
  EXPECT_NEAR(Tb_boost / Tb, 1.0, 1e-9);
}

// ------------------------------------------------------------------ DC motor --

TEST(DcMotor, NoLoadSpeedStallTorqueAndInductance) {
  DcMotor m;
  m.V_armature_V = 24;
  m.R_armature_ohm = 0.8;
  m.k_torque_Nm_A = 0.06;
  validate(m);
  EXPECT_DOUBLE_EQ(dc_no_load_speed_rad_s(m), 400);
  EXPECT_DOUBLE_EQ(dc_stall_torque_Nm(m), 0.06 * 24 / 0.8);
  EXPECT_NEAR(dc_steady(m, 24, 400).torque_Nm, 0, 1e-12);
  const auto stall = dc_steady(m, 24, 0);
  EXPECT_DOUBLE_EQ(stall.current_A, 30);
  const auto op = dc_steady(m, 24, 200);
  EXPECT_NEAR(op.P_electrical_W, op.P_copper_W + op.P_mechanical_W, 1e-9);
  // first-order current: after one time constant L/R, 1 - 1/e of the step
  m.L_armature_H = 0.008;
  DcMotorState st;
  const double tau = m.L_armature_H / m.R_armature_ohm, dt = 1e-5;
  int steps = static_cast<int>(std::lround(tau / dt));
  double E_el = 0, E_cu = 0;
  for (int k = 0; k < steps; ++k) {
    const auto o = dc_step(m, st, k * dt, dt, 0);
    E_el += o.P_electrical_W * dt;
    E_cu += o.P_copper_W * dt;
  }
  EXPECT_NEAR(st.current_A / 30, 1 - std::exp(-1.0), 1e-9);
  const double E_mag = 0.5 * m.L_armature_H * st.current_A * st.current_A;
  std::printf("DC L/R rise: energy balance error %.2e (left-point sums)\n", std::abs(E_el - E_cu - E_mag) / E_el);
  EXPECT_NEAR(E_el, E_cu + E_mag, 2e-3 * E_el);
}

// ----------------------------------------------------------------- gearbox --

TEST(Gearbox, RatedEfficiencyLightLoadAndOverrunning) {
  Gearbox g = gearbox_helical(20, 2, 500);
  g.no_load_loss_torque_Nm = 0.3;
  validate(g);
  const double w_in = rpm_to_rad_s(1450);
  const double T_in_rated = 500 / (20 * 0.94);
  const GearboxFlow rated = gearbox_from_input(g, T_in_rated, w_in);
  EXPECT_NEAR(rated.P_out_W / rated.P_in_W, 0.94, 1e-9);
  EXPECT_NEAR(rated.T_out_Nm, 500, 1e-6);
  EXPECT_NEAR(rated.omega_out_rad_s, w_in / 20, 1e-12);
  // light load: the no-load torque lowers the efficiency
  const GearboxFlow light = gearbox_from_input(g, 0.2 * T_in_rated, w_in);
  EXPECT_LT(light.P_out_W / light.P_in_W, 0.94 - 0.01);
  // overrunning (the load drives, the motor brakes): the gearbox still takes power
  const GearboxFlow over = gearbox_from_input(g, -0.5 * T_in_rated, w_in);
  EXPECT_LT(over.P_out_W, 0);  // the load supplies power ...
  EXPECT_LT(over.P_in_W, 0);   // ... the motor receives it ...
  EXPECT_GT(over.P_loss_W, 0);  // ... less the losses
  EXPECT_LT(std::abs(over.P_in_W), std::abs(over.P_out_W));
  // reversed rotation, motoring: same efficiency
  const GearboxFlow rev = gearbox_from_input(g, -T_in_rated, -w_in);
  EXPECT_NEAR(rev.P_out_W / rev.P_in_W, 0.94, 1e-9);
  // from_output inverts from_input in both directions
  for (double T_in : {T_in_rated, 0.3 * T_in_rated, -0.5 * T_in_rated}) {
    const GearboxFlow f = gearbox_from_input(g, T_in, w_in);
    EXPECT_NEAR(gearbox_from_output(g, f.T_out_Nm, w_in).T_in_Nm, T_in, 1e-9 * std::abs(T_in));
  }
  // loss torque on the input opposes motion
  EXPECT_LT(gearbox_loss_torque_Nm(g, T_in_rated, w_in), 0);
  EXPECT_GT(gearbox_loss_torque_Nm(g, T_in_rated, -w_in), 0);
  g.losses_on = false;
  EXPECT_NEAR(gearbox_from_input(g, T_in_rated, w_in).P_loss_W, 0, 1e-9);
  g.J_input_kg_m2 = 0.01;
  g.J_output_kg_m2 = 4;
  EXPECT_NEAR(gearbox_reflected_inertia_kg_m2(g), 0.01 + 4 / 400.0, 1e-15);
}

TEST(Gearbox, CemaPresetsAndBadRatios) {
  EXPECT_DOUBLE_EQ(gearbox_helical(5, 1).efficiency_rated, 0.95);
  EXPECT_DOUBLE_EQ(gearbox_helical(30, 2).efficiency_rated, 0.94);
  EXPECT_DOUBLE_EQ(gearbox_helical(100, 3).efficiency_rated, 0.93);
  EXPECT_DOUBLE_EQ(gearbox_worm(15).efficiency_rated, 0.90);
  EXPECT_DOUBLE_EQ(gearbox_worm(40).efficiency_rated, 0.70);
  EXPECT_DOUBLE_EQ(gearbox_worm(80).efficiency_rated, 0.50);
  EXPECT_DOUBLE_EQ(gearbox_v_belt(2).efficiency_rated, 0.94);
  EXPECT_DOUBLE_EQ(gearbox_roller_chain(2).efficiency_rated, 0.935);
  EXPECT_EQ(helical_stages_for_ratio(25), 2);
  const std::string zero = message_of([] { gearbox_helical(0, 1); });
  EXPECT_NE(zero.find("ratio = 0"), std::string::npos) << zero;
  EXPECT_NE(zero.find("expected a ratio omega_in/omega_out > 0"), std::string::npos) << zero;
  EXPECT_NE(message_of([] { gearbox_worm(-3); }).find("ratio = -3"), std::string::npos);
  EXPECT_NE(message_of([] { gearbox_worm(150); }).find("up to 100:1"), std::string::npos);
  EXPECT_NE(message_of([] { gearbox_helical(10, 4); }).find("stages = 4"), std::string::npos);
  Gearbox g = gearbox_helical(10, 1, 100);
  g.no_load_loss_torque_Nm = 1;  // more than (1 - 0.95) * 100/(10 * 0.95) = 0.53 N m
  EXPECT_NE(message_of([&] { validate(g); }).find("exceeds the whole loss at rated load"), std::string::npos);
}

// ------------------------------------------------- friction, coupling, limiter --

TEST(Friction, CoulombViscousRegularisedAndSwitchable) {
  RotaryFriction f;
  f.coulomb_torque_Nm = 2;
  f.viscous_Nm_s_rad = 0.1;
  f.friction_coefficient = 0.0015;
  f.bore_diameter_m = 0.05;
  f.regularisation_speed_rad_s = 0.01;
  validate(f);
  EXPECT_NEAR(friction_torque_Nm(f, 10, 1000), -(2 + 0.0015 * 1000 * 0.025) * std::tanh(1000.0) - 1, 1e-12);
  EXPECT_NEAR(friction_torque_Nm(f, -10), 2 * std::tanh(1000.0) + 1, 1e-12);
  EXPECT_EQ(friction_torque_Nm(f, 0), 0);
  EXPECT_NEAR(friction_torque_Nm(f, 0.001), -2 * std::tanh(0.1) - 1e-4, 1e-12);  // smooth near 0
  for (double w : {-5.0, -1e-4, 1e-4, 3.0}) EXPECT_GE(friction_power_W(f, w, 500), 0);
  f.coulomb_on = false;
  EXPECT_NEAR(friction_torque_Nm(f, 10), -1, 1e-12);
  f.viscous_on = false;
  EXPECT_EQ(friction_torque_Nm(f, 10), 0);
}

TEST(ShaftCouplingParts, SpringDamperSlipClutchAndShearPin) {
  TorsionalCoupling c{true, 1000, 2};
  TorqueLimiter none;
  TorqueLimiterState st;
  EXPECT_NEAR(coupling_torque_Nm(c, none, st, 0.01, 0.5), 10 + 1, 1e-12);
  EXPECT_NEAR(coupling_natural_frequency_rad_s(c, 0.01, 1.0), std::sqrt(1000 * 1.01 / 0.01), 1e-9);
  // slip clutch: the spring part stays at T_slip, the excess angle goes into slip
  TorqueLimiter clutch{TorqueLimiterKind::slip_clutch, 50};
  TorqueLimiterState cs;
  EXPECT_NEAR(coupling_torque_Nm(c, clutch, cs, 0.04, 0), 40, 1e-12);
  EXPECT_FALSE(cs.slipping);
  EXPECT_NEAR(coupling_torque_Nm(c, clutch, cs, 0.08, 0), 50, 1e-12);
  EXPECT_TRUE(cs.slipping);
  EXPECT_NEAR(cs.slip_angle_rad, 0.03, 1e-12);
  EXPECT_NEAR(cs.slipped_energy_J, 50 * 0.03, 1e-12);
  EXPECT_NEAR(coupling_torque_Nm(c, clutch, cs, 0.07, 0), 40, 1e-12);  // unloads elastically
  // shear pin: breaks once, for good
  TorqueLimiter pin{TorqueLimiterKind::shear_pin, 50};
  TorqueLimiterState ps;
  EXPECT_NEAR(coupling_torque_Nm(c, pin, ps, 0.045, 0), 45, 1e-12);
  EXPECT_EQ(coupling_torque_Nm(c, pin, ps, 0.06, 0), 0);
  EXPECT_TRUE(ps.broken);
  EXPECT_EQ(coupling_torque_Nm(c, pin, ps, 0.01, 0), 0);
  TorqueLimiterState rs;
  EXPECT_EQ(limit_rigid_torque_Nm(clutch, rs, 80), 50);
  EXPECT_EQ(limit_rigid_torque_Nm(clutch, rs, -80), -50);
  EXPECT_NE(message_of([] { validate(TorqueLimiter{TorqueLimiterKind::shear_pin, 0}); }).find("shear pin: limit_Nm = 0"),
            std::string::npos);
}

// --------------------------------------------------------------- protection --

TEST(Protection, ThermalTripTimeMatchesAnalyticForConstantOverload) {
  Protection p;
  p.thermal.enabled = true;
  p.thermal.I_set_A = 7.39;
  p.thermal.trip_class_s = 10;
  validate(p);
  // class definition: 7.2 I_set trips after t_class
  EXPECT_NEAR(thermal_trip_time_s(p.thermal, 7.2 * 7.39), 10, 1e-12);
  for (double k : {1.5, 3.0, 7.2}) {
    const double I = k * 7.39, dt = 1e-3;
    const double t_an = thermal_trip_time_s(p.thermal, I);
    ProtectionState st;
    double t = 0;
    while (!st.tripped && t < 1e5) {
      protection_step(p, st, I, t, dt);
      t += dt;
    }
    std::printf("I = %.1f I_N: trip at %.4f s, analytic %.4f s\n", k, st.t_trip_s, t_an);
    EXPECT_EQ(st.reason, "thermal overload");
    EXPECT_NEAR(st.t_trip_s, t_an, 1e-6 * t_an);
  }
  // rated current never trips; cooling lowers the image
  ProtectionState st;
  for (int k = 0; k < 100000; ++k) protection_step(p, st, 7.39, k * 0.1, 0.1);
  EXPECT_FALSE(st.tripped);
  protection_step(p, st, 3 * 7.39, 0, 1.0);
  const double hot = st.i2t_A2s;
  protection_step(p, st, 0.5 * 7.39, 1, 1.0);
  EXPECT_LT(st.i2t_A2s, hot);
}

TEST(Protection, OvercurrentAfterDelay) {
  Protection p;
  p.overcurrent = {true, 7.39, 8, 0.02};
  ProtectionState st;
  protection_step(p, st, 10 * 7.39, 0, 0.01);
  EXPECT_FALSE(st.tripped);
  protection_step(p, st, 5 * 7.39, 0.01, 0.01);  // dips below: the timer restarts
  protection_step(p, st, 10 * 7.39, 0.02, 0.01);
  EXPECT_FALSE(st.tripped);
  protection_step(p, st, 10 * 7.39, 0.03, 0.01);
  EXPECT_TRUE(st.tripped);
  EXPECT_EQ(st.reason, "overcurrent");
  EXPECT_NEAR(st.t_trip_s, 0.04, 1e-12);
}

// ------------------------------------------------------------- drive_step --

namespace {
struct StartResult {
  double t_90_s = -1;  // time to 90 % of synchronous speed
  double peak_current_A = 0;
  double final_speed_rpm = 0;
  bool tripped = false;
  double t_trip_s = 0;
};

// Rotor + reflected load inertia with a constant load torque: J dω/dt = T − T_load.
StartResult start(const DriveParams& p, double J, double T_load, double t_end, double dt = 1e-4) {
  DriveState st;
  StartResult r;
  double w = 0;
  const double ws = rpm_to_rad_s(1500);
  for (double t = 0; t < t_end; t += dt) {
    const DriveOutput o = drive_step(p, st, t, dt, w);
    r.peak_current_A = std::max(r.peak_current_A, o.current_A);
    const double Tl = (w > 0 || o.torque_Nm > T_load) ? T_load : o.torque_Nm;  // static load holds at rest
    w += (o.torque_Nm - Tl) / J * dt;
    if (r.t_90_s < 0 && w >= 0.9 * ws) r.t_90_s = t;
  }
  r.final_speed_rpm = rad_s_to_rpm(w);
  r.tripped = st.protection.tripped;
  r.t_trip_s = st.protection.t_trip_s;
  return r;
}
}  // namespace

TEST(Drive, DirectOnLineStarDeltaAndVfdStarts) {
  const InductionMotorCircuit m = preset("IM_5HP_400V_50Hz");
  const double J = m.J_rotor_kg_m2 + 0.1, T_load = 20;
  DriveParams dol{InductionDrive{m, DirectOnLine{}}, {}};
  validate(dol);
  const StartResult a = start(dol, J, T_load, 3);
  StarDelta sd;
  sd.switch_speed_rad_s = rpm_to_rad_s(1300);
  DriveParams yd{InductionDrive{m, sd}, {}};
  const StartResult b = start(yd, J, 5, 6);  // star-delta needs a light load
  VfdRamp v;
  v.ramp_time_s = 2;
  v.V_boost_V = 20;
  DriveParams vfd{InductionDrive{m, v}, {}};
  const StartResult c = start(vfd, J, T_load, 4);
  std::printf("DOL: 90 %% speed at %.3f s, peak %.1f A; star-delta (5 N m): %.3f s, peak %.1f A; VFD: %.3f s, peak %.1f A\n",
              a.t_90_s, a.peak_current_A, b.t_90_s, b.peak_current_A, c.t_90_s, c.peak_current_A);
  EXPECT_GT(a.t_90_s, 0);
  EXPECT_NEAR(a.peak_current_A, 50.885, 0.1);  // the locked-rotor current
  EXPECT_NEAR(a.final_speed_rpm, 1500 * (1 - 0.0393 * 20 / 24.72), 5);
  EXPECT_GT(b.t_90_s, 0);
  EXPECT_LT(b.peak_current_A, a.peak_current_A);
  EXPECT_GT(c.t_90_s, 1.5);  // follows the ramp
  EXPECT_LT(c.peak_current_A, 0.5 * a.peak_current_A);
}

TEST(Drive, BlockedRotorTripsThermalRelayAndCutsTorque) {
  const InductionMotorCircuit m = preset("IM_5HP_400V_50Hz");
  DriveParams p{InductionDrive{m, DirectOnLine{}}, {}};
  p.protection.thermal = {true, 7.39, 10, 1.0, 1.0};
  DriveState st;
  double t = 0;
  const double dt = 1e-3;
  while (!st.protection.tripped && t < 100) {
    drive_step(p, st, t, dt, 0);
    t += dt;
  }
  const double I_lr = induction_at_slip(m, rated_supply(m), 1).current_A;
  EXPECT_NEAR(st.protection.t_trip_s, thermal_trip_time_s(p.protection.thermal, I_lr), 1e-6);
  const DriveOutput after = drive_step(p, st, t, dt, 0);
  EXPECT_TRUE(after.tripped);
  EXPECT_EQ(after.torque_Nm, 0);
  EXPECT_EQ(after.current_A, 0);
}

TEST(Drive, SpeedSourceAndDcMotor) {
  SpeedSource s{rpm_to_rad_s(60), 2, 1};
  DriveParams p{s, {}};
  validate(p);
  DriveState st;
  const DriveOutput o = drive_step(p, st, 2, 1e-3, 0);
  EXPECT_TRUE(o.speed_prescribed);
  EXPECT_NEAR(o.target_speed_rad_s, rpm_to_rad_s(30), 1e-12);
  EXPECT_NEAR(o.target_angle_rad, 0.5 * rpm_to_rad_s(60) * 0.5, 1e-12);
  EXPECT_NEAR(speed_source_angle_rad(s, 5), rpm_to_rad_s(60) * 3, 1e-12);
  EXPECT_NEAR(speed_source_acceleration_rad_s2(s, 2), rpm_to_rad_s(60) / 2, 1e-12);
  DcMotor dc;
  dc.V_armature_V = 12;
  dc.R_armature_ohm = 2;
  dc.k_torque_Nm_A = 0.02;
  DriveParams pd{dc, {}};
  DriveState sd;
  const DriveOutput od = drive_step(pd, sd, 0, 1e-3, 300);
  EXPECT_NEAR(od.current_A, (12 - 6) / 2.0, 1e-12);
  EXPECT_NEAR(od.P_electrical_W, od.P_mechanical_W + od.P_loss_W, 1e-12);
  EXPECT_NE(message_of([] { validate(DriveParams{DcMotor{24, 0, 0.05}, {}}); }).find("DC motor: R_armature_ohm = 0"),
            std::string::npos);
}

// ---------------------------------------------------------------------------
// Mass properties of closed meshes (machine/mass_properties.hpp): exact for a
// polyhedron, so a box and a polygonal tube match their closed forms to
// round-off; the smooth tube's I = 1/2 m (R^2 + r^2) is met within the polygon's
// deficit 1 - (2 + cos a)/3 ~ a^2/6 (a = 2 pi / n); the parametric screw matches
// a solid shaft plus axially extruded helicoid flights within its polygon and
// flight-end discretisation.
#include <array>
#include <vector>

#include "geometry/screw.hpp"
#include "machine/mass_properties.hpp"

namespace {

using augur::Vec3;
using Tris = std::vector<std::array<int, 3>>;

// outward-wound box [0,a] x [0,b] x [0,c] shifted by o
void box_mesh(double a, double b, double c, const Vec3& o, std::vector<Vec3>& V, Tris& T) {
  V.clear();
  T.clear();
  for (int k = 0; k < 8; ++k) V.push_back(o + Vec3{(k & 1) * a, ((k >> 1) & 1) * b, ((k >> 2) & 1) * c});
  // quads (outward, counter-clockwise seen from outside)
  const int q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4}, {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : q) {
    T.push_back({f[0], f[1], f[2]});
    T.push_back({f[0], f[2], f[3]});
  }
}

// regular n-gon tube (outer radius R, inner r, circumradii) along z from 0 to h
void tube_mesh(int n, double R, double r, double h, std::vector<Vec3>& V, Tris& T) {
  V.clear();
  T.clear();
  auto id = [n](int ring, int k) { return ring * n + (k % n); };  // rings: outer lo, outer hi, inner lo, inner hi
  for (int ring = 0; ring < 4; ++ring)
    for (int k = 0; k < n; ++k) {
      const double phi = 2 * M_PI * k / n, rad = ring < 2 ? R : r, z = ring % 2 ? h : 0;
      V.push_back({rad * std::cos(phi), rad * std::sin(phi), z});
    }
  for (int k = 0; k < n; ++k) {
    const int ol = id(0, k), ol1 = id(0, k + 1), oh = id(1, k), oh1 = id(1, k + 1);
    const int il = id(2, k), il1 = id(2, k + 1), ih = id(3, k), ih1 = id(3, k + 1);
    T.push_back({ol, ol1, oh1});  // outer wall, facing out
    T.push_back({ol, oh1, oh});
    T.push_back({il, ih1, il1});  // inner wall, facing the bore
    T.push_back({il, ih, ih1});
    T.push_back({oh, oh1, ih1});  // top annulus, +z
    T.push_back({oh, ih1, ih});
    T.push_back({ol, il1, ol1});  // bottom annulus, -z
    T.push_back({ol, il, il1});
  }
}

}  // namespace

TEST(MassProperties, BoxIsExact) {
  std::vector<Vec3> V;
  Tris T;
  const double a = 0.3, b = 0.2, c = 0.5, rho = 7850;
  box_mesh(a, b, c, {100.0, -50.0, 20.0}, V, T);  // far from the origin: no digits lost
  const MeshMassProperties mp = mesh_mass_properties(V, T);
  ASSERT_TRUE(mp.closed());
  const double m = rho * a * b * c;
  EXPECT_NEAR(mp.volume_m3, a * b * c, 1e-13);
  EXPECT_NEAR(mp.centroid_m.x, 100.15, 1e-11);
  EXPECT_NEAR(mp.centroid_m.z, 20.25, 1e-11);
  // about the central z axis, and about a parallel edge axis (+ m d^2)
  const Vec3 cz = mp.centroid_m;
  EXPECT_NEAR(moment_about_axis_kg_m2(mp, rho, cz, {0, 0, 1}), m * (a * a + b * b) / 12, 1e-10 * m);
  EXPECT_NEAR(moment_about_axis_kg_m2(mp, rho, {100.0, -50.0, 0}, {0, 0, -2}), m * (a * a + b * b) / 3, 1e-10 * m);
  // about the body diagonal: d.I.d with the principal moments
  const Vec3 d = augur::normalized(Vec3{a, b, c});
  const double Id = m / 12 * ((b * b + c * c) * d.x * d.x + (a * a + c * c) * d.y * d.y + (a * a + b * b) * d.z * d.z);
  EXPECT_NEAR(moment_about_axis_kg_m2(mp, rho, cz, d), Id, 1e-10 * m);
  // an open box (one face missing) has no volume: reported, with its unpaired edges
  T.pop_back();
  EXPECT_FALSE(mesh_mass_properties(V, T).closed());
  EXPECT_EQ(mesh_mass_properties(V, T).unpaired_edges, 3);
  // inward winding: negative volume
  box_mesh(a, b, c, {}, V, T);
  for (auto& t : T) std::swap(t[1], t[2]);
  EXPECT_NEAR(mesh_mass_properties(V, T).volume_m3, -a * b * c, 1e-13);
}

TEST(MassProperties, TubeMatchesPolygonAndCircle) {
  std::vector<Vec3> V;
  Tris T;
  const double R = 0.05, r = 0.03, h = 0.4, rho = 2700;
  for (int n : {12, 64, 256}) {
    tube_mesh(n, R, r, h, V, T);
    const MeshMassProperties mp = mesh_mass_properties(V, T);
    ASSERT_TRUE(mp.closed()) << n;
    const double a = 2 * M_PI / n, m = rho * mp.volume_m3;
    EXPECT_NEAR(mp.volume_m3, n * std::sin(a) / 2 * (R * R - r * r) * h, 1e-14);
    const double I = moment_about_axis_kg_m2(mp, rho, {0, 0, 0}, {0, 0, 1});
    // polygon: exact;  circle: within the deficit
    EXPECT_NEAR(I, 0.5 * m * (R * R + r * r) * (2 + std::cos(a)) / 3, 1e-12 * I) << n;
    EXPECT_NEAR(I / (0.5 * m * (R * R + r * r)), 1.0, a * a / 6 * 1.01) << n;
  }
}

TEST(MassProperties, ParametricScrewIsClosedAndMatchesShaftPlusHelicoid) {
  augur::geometry::ScrewParams p;  // D 0.1, d 0.04, pitch 0.1, flight 5 mm, L 0.5, edge D/32
  for (int starts : {1, 2}) {
    p.starts = starts;
    p.axis_point_m = {0.2, 0.1, -0.3};
    p.axis = {1, 0, 0};
    const augur::dem::TriMesh mesh = augur::geometry::make_screw(p);
    EXPECT_EQ(mesh.num_open_edges(), 0);
    const MeshMassProperties mp = mesh_mass_properties(mesh.vertices(), mesh.triangles());
    ASSERT_TRUE(mp.closed()) << "unpaired edges " << mp.unpaired_edges;
    const double rho = 7850, R = 0.05, rs = 0.02, L = p.length_m, t = p.flight_thickness_m;
    // flights: each start turns through Phi = 2 pi (flighted length - t) / pitch; every
    // radius carries the axial thickness t, so per radian: t (R^2 - rs^2)/2 of volume
    // and t (R^4 - rs^4)/4 of polar moment
    const double z0 = 0.5 * t, Phi = 2 * M_PI * (L - 2 * z0 - t) / p.pitch_m;
    const double V = M_PI * rs * rs * L + starts * Phi * t * (R * R - rs * rs) / 2;
    const double I = rho * (M_PI * rs * rs * rs * rs * L / 2 + starts * Phi * t * (R * R * R * R - rs * rs * rs * rs) / 4);
    // tolerance: the polygon's deficit (angle a <= edge / R per column: a^2/3 on I) and
    // the last flight sample snapped to a column (at most a of Phi)
    const double a = p.outer_diameter_m / 32 / R, tol = a * a / 3 + a / Phi;
    const double Im = moment_about_axis_kg_m2(mp, rho, p.axis_point_m, p.axis);
    std::printf("screw, %d start(s): V %.6e m^3 (estimate %.6e), I %.6e kg m^2 (estimate %.6e), tolerance %.2e\n", starts,
                mp.volume_m3, V, Im, I, tol);
    EXPECT_NEAR(mp.volume_m3 / V, 1, tol);
    EXPECT_NEAR(Im / I, 1, tol);
    EXPECT_LT(Im / I, 1) << "an inscribed polygon has less inertia than the circle";
  }
}
