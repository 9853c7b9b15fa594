#include "machine/induction_motor.hpp"

#include <cmath>
#include <complex>

#include "machine/common.hpp"

namespace augur::machine {

using cplx = std::complex<double>;

namespace {

// Z_m = jXm ∥ R_fe (R_fe infinite: jXm).
cplx magnetising_impedance(const InductionMotorCircuit& m, double w_e) {
  const cplx jxm(0, w_e * m.Lm_H);
  if (!std::isfinite(m.R_fe_ohm)) return jxm;
  return jxm * m.R_fe_ohm / (jxm + m.R_fe_ohm);
}

// Phase voltage of the star equivalent and the factor from circuit current to line current.
void phase_voltage(const Supply& supply, double& U, double& line_factor) {
  U = supply.V_line_V / kSqrt3;
  line_factor = 1;
  if (supply.star) {
    U /= kSqrt3;
    line_factor = 1 / kSqrt3;
  }
}

}  // namespace

InductionMotorCircuit circuit_from_total_inductances(int poles, double J_kg_m2, double Ls_H, double Lr_H,
                                                     double Lm_H, double Rs_ohm, double Rr_ohm, double f_Hz,
                                                     double V_line_V, double P_rated_W) {
  InductionMotorCircuit m;
  m.poles = poles;
  m.J_rotor_kg_m2 = J_kg_m2;
  m.Lls_H = Ls_H - Lm_H;
  m.Llr_H = Lr_H - Lm_H;
  m.Lm_H = Lm_H;
  m.Rs_ohm = Rs_ohm;
  m.Rr_ohm = Rr_ohm;
  m.f_rated_Hz = f_Hz;
  m.V_line_rated_V = V_line_V;
  m.P_rated_W = P_rated_W;
  validate(m);
  return m;
}

void validate(const InductionMotorCircuit& m) {
  const std::string part = "induction motor";
  if (m.poles <= 0 || m.poles % 2 != 0)
    bad_drive_data(part, "poles", m.poles, "expected an even number >= 2");
  require_positive(part, "f_rated_Hz", m.f_rated_Hz);
  require_positive(part, "V_line_rated_V", m.V_line_rated_V);
  require_positive(part, "P_rated_W", m.P_rated_W, true);
  require_positive(part, "Rs_ohm", m.Rs_ohm, true);
  require_positive(part, "Rr_ohm", m.Rr_ohm);
  require_positive(part, "deep_bar_factor", m.deep_bar_factor, true);
  require_positive(part, "deep_bar_exponent", m.deep_bar_exponent);
  require_positive(part, "deep_bar_reactance_factor", m.deep_bar_reactance_factor, true);
  require_positive(part, "Lls_H (= Ls - Lm)", m.Lls_H, true);
  require_positive(part, "Llr_H (= Lr - Lm)", m.Llr_H, true);
  require_positive(part, "Lm_H", m.Lm_H);
  if (!(m.R_fe_ohm > 0)) bad_drive_data(part, "R_fe_ohm", m.R_fe_ohm, "expected > 0 (infinity: no core loss)");
  require_positive(part, "J_rotor_kg_m2", m.J_rotor_kg_m2, true);
}

double synchronous_speed_rad_s(const InductionMotorCircuit& m, double f_Hz) {
  return 2 * kPi * f_Hz / (m.poles / 2.0);
}

Supply rated_supply(const InductionMotorCircuit& m) { return Supply{m.V_line_rated_V, m.f_rated_Hz, false}; }

InductionOperatingPoint induction_at_slip(const InductionMotorCircuit& m, const Supply& supply, double slip) {
  InductionOperatingPoint op;
  op.slip = slip;
  op.omega_sync_rad_s = synchronous_speed_rad_s(m, supply.f_Hz);
  op.omega_rad_s = (1 - slip) * op.omega_sync_rad_s;
  if (!(supply.V_line_V > 0) || !(supply.f_Hz > 0)) return op;
  double U = 0, line_factor = 1;
  phase_voltage(supply, U, line_factor);
  const double w_e = 2 * kPi * supply.f_Hz;
  const cplx zs(m.Rs_ohm, w_e * m.Lls_H);
  const cplx zm = magnetising_impedance(m, w_e);
  cplx is, ir, e;
  if (slip == 0) {  // rotor branch open
    is = U / (zs + zm);
    ir = 0;
    e = is * zm;
  } else {
    const double f_r = slip * supply.f_Hz;
    const cplx zr(rotor_resistance_ohm(m, f_r) / slip, w_e * rotor_leakage_inductance_H(m, f_r));
    is = U / (zs + zm * zr / (zm + zr));
    ir = is * zm / (zm + zr);
    e = ir * zr;
  }
  const cplx s_in = 3.0 * U * std::conj(is);  // complex power drawn
  op.P_electrical_W = s_in.real();
  op.Q_reactive_var = s_in.imag();
  op.P_stator_copper_W = 3 * std::norm(is) * m.Rs_ohm;
  op.P_core_W = std::isfinite(m.R_fe_ohm) ? 3 * std::norm(e) / m.R_fe_ohm : 0.0;
  op.P_rotor_copper_W = 3 * std::norm(ir) * rotor_resistance_ohm(m, slip * supply.f_Hz);
  op.P_airgap_W = slip == 0 ? 0.0 : op.P_rotor_copper_W / slip;
  op.torque_Nm = op.P_airgap_W / op.omega_sync_rad_s;
  op.P_mechanical_W = op.torque_Nm * op.omega_rad_s;
  op.current_A = std::abs(is) * line_factor;
  op.rotor_current_A = std::abs(ir);
  op.power_factor = op.P_electrical_W / (3 * U * std::abs(is));
  op.efficiency = (op.P_mechanical_W > 0 && op.P_electrical_W > 0) ? op.P_mechanical_W / op.P_electrical_W : 0.0;
  return op;
}

InductionOperatingPoint induction_operating_point(const InductionMotorCircuit& m, const Supply& supply,
                                                  double omega_rad_s) {
  const double ws = synchronous_speed_rad_s(m, supply.f_Hz);
  if (!(ws > 0)) {
    InductionOperatingPoint op;
    op.omega_rad_s = omega_rad_s;
    return op;
  }
  InductionOperatingPoint op = induction_at_slip(m, supply, (ws - omega_rad_s) / ws);
  op.omega_rad_s = omega_rad_s;  // exact, not re-derived from the slip
  op.P_mechanical_W = op.torque_Nm * omega_rad_s;
  return op;
}

double rotor_resistance_ohm(const InductionMotorCircuit& m, double f_rotor_Hz) {
  if (m.deep_bar_factor == 0) return m.Rr_ohm;
  return m.Rr_ohm * (1 + m.deep_bar_factor * std::pow(std::abs(f_rotor_Hz) / m.f_rated_Hz, m.deep_bar_exponent));
}

double rotor_leakage_inductance_H(const InductionMotorCircuit& m, double f_rotor_Hz) {
  if (m.deep_bar_reactance_factor == 0) return m.Llr_H;
  return m.Llr_H / (1 + m.deep_bar_reactance_factor * std::pow(std::abs(f_rotor_Hz) / m.f_rated_Hz, m.deep_bar_exponent));
}

Breakdown induction_breakdown(const InductionMotorCircuit& m, const Supply& supply) {
  Breakdown b;
  if (!(supply.V_line_V > 0) || !(supply.f_Hz > 0)) return b;
  if (m.deep_bar_factor > 0 || m.deep_bar_reactance_factor > 0) {
    // slip-dependent rotor resistance: largest torque on (0, 1] by a log scan and golden section
    double best = 0, s_best = 1;
    const int n = 120;
    for (int k = 0; k <= n; ++k) {
      const double sl = std::pow(10.0, -4.0 + 4.0 * k / n);
      const double T = induction_at_slip(m, supply, sl).torque_Nm;
      if (T > best) {
        best = T;
        s_best = sl;
      }
    }
    double lo = std::max(1e-4, s_best / std::pow(10.0, 4.0 / n)), hi = std::min(1.0, s_best * std::pow(10.0, 4.0 / n));
    const double g = 0.5 * (std::sqrt(5.0) - 1);
    for (int it = 0; it < 80; ++it) {
      const double a = hi - g * (hi - lo), c = lo + g * (hi - lo);
      if (induction_at_slip(m, supply, a).torque_Nm > induction_at_slip(m, supply, c).torque_Nm)
        hi = c;
      else
        lo = a;
    }
    b.slip = 0.5 * (lo + hi);
    b.torque_Nm = induction_at_slip(m, supply, b.slip).torque_Nm;
    return b;
  }
  double U = 0, line_factor = 1;
  phase_voltage(supply, U, line_factor);
  const double w_e = 2 * kPi * supply.f_Hz;
  const cplx zs(m.Rs_ohm, w_e * m.Lls_H);
  const cplx zm = magnetising_impedance(m, w_e);
  const cplx vth = U * zm / (zs + zm);
  const cplx zth = zs * zm / (zs + zm);
  const double mag = std::abs(zth + cplx(0, w_e * m.Llr_H));
  b.slip = m.Rr_ohm / mag;
  b.torque_Nm = 3 * std::norm(vth) / (2 * synchronous_speed_rad_s(m, supply.f_Hz) * (zth.real() + mag));
  return b;
}

InductionCharacteristics induction_characteristics(const InductionMotorCircuit& m) {
  validate(m);
  InductionCharacteristics c;
  const Supply sup = rated_supply(m);
  const double ws = synchronous_speed_rad_s(m, m.f_rated_Hz);
  c.sync_speed_rpm = rad_s_to_rpm(ws);
  const Breakdown b = induction_breakdown(m, sup);
  c.breakdown_slip = b.slip;
  c.breakdown_torque_Nm = b.torque_Nm;
  const InductionOperatingPoint lr = induction_at_slip(m, sup, 1.0);
  c.locked_rotor_torque_Nm = lr.torque_Nm;
  c.locked_rotor_current_A = lr.current_A;
  if (m.P_rated_W > 0) {
    // first crossing of P_mech = P_rated from s = 0 upwards (geometric scan, then bisection)
    double lo = 0, hi = 0;
    for (double sl = 1e-6; sl <= 1.0; sl *= 1.05) {
      if (induction_at_slip(m, sup, sl).P_mechanical_W >= m.P_rated_W) {
        hi = sl;
        break;
      }
      lo = sl;
    }
    if (hi == 0)
      bad_drive_data("induction motor", "P_rated_W", m.P_rated_W,
                     "more shaft power than the circuit delivers at any slip at rated supply");
    for (int it = 0; it < 200 && hi - lo > 1e-15 * hi; ++it) {
      const double mid = 0.5 * (lo + hi);
      (induction_at_slip(m, sup, mid).P_mechanical_W < m.P_rated_W ? lo : hi) = mid;
    }
    const InductionOperatingPoint rated = induction_at_slip(m, sup, 0.5 * (lo + hi));
    c.rated_slip = rated.slip;
    c.rated_speed_rpm = rad_s_to_rpm(rated.omega_rad_s);
    c.rated_torque_Nm = rated.torque_Nm;
    c.rated_current_A = rated.current_A;
    c.rated_power_factor = rated.power_factor;
    c.rated_efficiency = rated.efficiency;
  }
  return c;
}

}  // namespace augur::machine
