#include "machine/gearbox.hpp"

#include <cmath>
#include <sstream>

#include "machine/common.hpp"

namespace augur::machine {

void validate(const Gearbox& g) {
  const std::string part = g.name.empty() ? "gearbox" : g.name;
  if (!std::isfinite(g.ratio) || g.ratio <= 0)
    bad_drive_data(part, "ratio", g.ratio, "expected a ratio omega_in/omega_out > 0 (a zero or negative ratio is not a gearbox)");
  if (!(g.efficiency_rated > 0 && g.efficiency_rated <= 1))
    bad_drive_data(part, "efficiency_rated", g.efficiency_rated, "expected a value in (0, 1]");
  require_positive(part, "no_load_loss_torque_Nm", g.no_load_loss_torque_Nm, true);
  require_positive(part, "rated_output_torque_Nm", g.rated_output_torque_Nm, true);
  require_positive(part, "J_input_kg_m2", g.J_input_kg_m2, true);
  require_positive(part, "J_output_kg_m2", g.J_output_kg_m2, true);
  require_positive(part, "regularisation_speed_rad_s", g.regularisation_speed_rad_s, true);
  if (g.losses_on && g.no_load_loss_torque_Nm > 0) {
    if (g.rated_output_torque_Nm <= 0)
      bad_drive_data(part, "rated_output_torque_Nm", g.rated_output_torque_Nm,
                     "needed (> 0) with a no-load loss torque, to place the rated efficiency");
    if (gearbox_load_coefficient(g) < 0) {
      std::ostringstream os;
      os << "exceeds the whole loss at rated load, (1 - eta) T_in,rated = "
         << (1 - g.efficiency_rated) * g.rated_output_torque_Nm / (g.ratio * g.efficiency_rated) << " N m";
      bad_drive_data(part, "no_load_loss_torque_Nm", g.no_load_loss_torque_Nm, os.str());
    }
  }
}

double gearbox_load_coefficient(const Gearbox& g) {
  if (!g.losses_on) return 0;
  double c = 1 - g.efficiency_rated;
  if (g.no_load_loss_torque_Nm > 0 && g.rated_output_torque_Nm > 0)
    c -= g.no_load_loss_torque_Nm * g.ratio * g.efficiency_rated / g.rated_output_torque_Nm;
  return c;
}

double gearbox_reflected_inertia_kg_m2(const Gearbox& g) {
  return g.J_input_kg_m2 + g.J_output_kg_m2 / (g.ratio * g.ratio);
}

double gearbox_loss_torque_Nm(const Gearbox& g, double T_drive_in_Nm, double omega_in_rad_s) {
  if (!g.losses_on) return 0;
  const double L = g.no_load_loss_torque_Nm + gearbox_load_coefficient(g) * std::abs(T_drive_in_Nm);
  return -L * smooth_sign(omega_in_rad_s, g.regularisation_speed_rad_s);
}

namespace {
GearboxFlow finish(const Gearbox& g, double T_in, double T_out, double w_in) {
  GearboxFlow f;
  f.T_in_Nm = T_in;
  f.T_out_Nm = T_out;
  f.omega_in_rad_s = w_in;
  f.omega_out_rad_s = w_in / g.ratio;
  f.P_in_W = T_in * w_in;
  f.P_out_W = T_out * f.omega_out_rad_s;
  f.P_loss_W = f.P_in_W - f.P_out_W;
  return f;
}
}  // namespace

GearboxFlow gearbox_from_input(const Gearbox& g, double T_in, double w_in) {
  const double sg = g.losses_on ? smooth_sign(w_in, g.regularisation_speed_rad_s) : 0.0;
  const double c = gearbox_load_coefficient(g), T0 = g.losses_on ? g.no_load_loss_torque_Nm : 0.0;
  double Tm = 0;  // T_out/i
  if (T_in * w_in > 0) {
    Tm = T_in - sg * (T0 + c * std::abs(T_in));  // the motor drives: T_drive = |T_in|
  } else {
    // the load drives (or nothing does): T_drive = |T_out|/i, and T_out/i has the sign of -w, so
    // T_out/i = T_in - sg T0 - sg c |T_out/i|  gives  T_out/i = (T_in - sg T0)/(1 - c |sg|)
    Tm = (T_in - sg * T0) / (1 - c * std::abs(sg));
  }
  return finish(g, T_in, Tm * g.ratio, w_in);
}

GearboxLine gearbox_input_line(const Gearbox& g, bool motor_drives, double w_in) {
  const double sg = g.losses_on ? smooth_sign(w_in, g.regularisation_speed_rad_s) : 0.0;
  const double c = gearbox_load_coefficient(g), T0 = g.losses_on ? g.no_load_loss_torque_Nm : 0.0;
  const double k = 1 - c * std::abs(sg);
  // the motor drives: T_in - sg (T0 + c |T_in|) = T_out/i with T_in of the sign of w;
  // the load drives: T_in = T_out/i + sg (T0 + c |T_out/i|) with T_out/i of the sign of -w
  if (motor_drives) return {1 / (g.ratio * k), sg * T0 / k};
  return {k / g.ratio, sg * T0};
}

GearboxFlow gearbox_from_output(const Gearbox& g, double T_out, double w_in) {
  const GearboxLine l = gearbox_input_line(g, T_out / g.ratio * w_in > 0, w_in);
  return finish(g, l.slope * T_out + l.offset_Nm, T_out, w_in);
}

Gearbox gearbox_helical(double ratio, int stages, double rated_output_torque_Nm) {
  if (stages < 1 || stages > 3)
    bad_drive_data("helical gearbox", "stages", stages, "expected 1, 2 or 3 (CEMA efficiencies 0.95 / 0.94 / 0.93)");
  Gearbox g;
  g.name = "helical gearbox (" + std::to_string(stages) + " stage" + (stages > 1 ? "s)" : ")");
  g.ratio = ratio;
  g.efficiency_rated = 0.96 - 0.01 * stages;
  g.rated_output_torque_Nm = rated_output_torque_Nm;
  validate(g);
  return g;
}

int helical_stages_for_ratio(double ratio) {
  if (!std::isfinite(ratio) || ratio <= 0) bad_drive_data("helical gearbox", "ratio", ratio, "expected > 0");
  if (ratio <= 6.3) return 1;
  if (ratio <= 40) return 2;
  if (ratio <= 250) return 3;
  bad_drive_data("helical gearbox", "ratio", ratio, "expected at most 250 for three helical stages");
}

Gearbox gearbox_worm(double ratio, double rated_output_torque_Nm) {
  Gearbox g;
  g.name = "worm gearbox";
  g.ratio = ratio;
  if (!std::isfinite(ratio) || ratio <= 0 || ratio > 100)
    bad_drive_data(g.name, "ratio", ratio, "expected in (0, 100] (CEMA worm efficiencies cover up to 100:1)");
  g.efficiency_rated = ratio <= 20 ? 0.90 : (ratio <= 60 ? 0.70 : 0.50);
  g.rated_output_torque_Nm = rated_output_torque_Nm;
  validate(g);
  return g;
}

Gearbox gearbox_v_belt(double ratio) {
  Gearbox g;
  g.name = "V-belt drive";
  g.ratio = ratio;
  g.efficiency_rated = 0.94;
  validate(g);
  return g;
}

Gearbox gearbox_roller_chain(double ratio) {
  Gearbox g;
  g.name = "roller chain drive";
  g.ratio = ratio;
  g.efficiency_rated = 0.935;
  validate(g);
  return g;
}

}  // namespace augur::machine
