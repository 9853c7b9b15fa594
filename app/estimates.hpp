// Hand calculations of a screw conveyor: capacity and drive power after
// ANSI/CEMA 350 and ISO 7119 / DIN 15262, for comparison with a simulation
// (summary.json "estimates") and for sizing a drive.  No dependency on the runner.
//
// Capacity (both standards; CEMA writes it in ft^3/h with inches):
//   Q_v = (pi/4)(D^2 - d^2) p n phi              m^3/s, n in rev/s, phi = fill fraction of the annulus
//   m_dot = rho_bulk Q_v
// CEMA 350 power at the screw shaft (hp; C ft^3/h, L ft, W lb/ft^3, N rpm):
//   HP_f = L N F_d F_b / 1e6                      friction (empty conveyor)
//   HP_m = C L W F_f F_m F_p / 1e6                material
//   motor HP = (HP_f + HP_m) F_o / e               F_o overload factor, e drive efficiency (both inputs)
// ISO 7119 / DIN 15262 power (kW; I_m t/h, L and H m, D m):
//   P_H = I_m L lambda / 367,  P_N = D L / 20,  P_st = I_m H / 367 with H = L sin(incline)
// Reference values: tests/reference/README.md (project_screw_D250_d139_analytical_capacity_power.csv).
#pragma once

#include <string>

#include "io/run_output.hpp"

namespace augur::app {

struct ScrewGeometry {
  double outer_diameter_m = 0;   // flight tip
  double shaft_diameter_m = 0;   // core pipe or shaft
  double pitch_m = 0;
  double length_m = 0;           // conveying length
  double incline_rad = 0;        // conveying direction above the horizontal (< 0: downhill)
};

// Material and conveyor factors of the two methods.
struct BulkMaterial {
  double bulk_density_kg_m3 = 0;
  std::string loading_class = "30A";   // CEMA trough loading: 15, 30A, 30B, 45, 95 (%)
  double material_factor = 1;          // CEMA F_m
  double progress_resistance = 2;      // ISO 7119 lambda
  double hanger_bearing_factor = 1;    // CEMA F_b (1: ball bearings or no hangers)
  double flight_factor = 1;            // CEMA F_f (1: standard flights)
  double paddle_factor = 1;            // CEMA F_p (1: no paddles)
  double diameter_factor = 0;          // CEMA F_d (<= 0: from the table by diameter, cema_diameter_factor)
  double overload_factor = 1;          // CEMA F_o
  double drive_efficiency = 1;         // CEMA e
};

struct ScrewEstimates {
  double speed_rpm = 0, fill = 0;
  double volume_flow_m3_s = 0, mass_flow_kg_s = 0;
  struct Cema {
    double diameter_factor = 0;        // F_d used
    double friction_W = 0;             // HP_f
    double material_W = 0;             // HP_m
    double shaft_W = 0;                // HP_f + HP_m
    double motor_W = 0;                // (HP_f + HP_m) F_o / e
  } cema;
  struct Iso {
    double progress_W = 0;             // P_H
    double no_load_W = 0;              // P_N
    double lift_W = 0;                 // P_st
    double total_W = 0;                // P_H + P_N + P_st
  } iso;
};

// Both estimates at a screw speed (rev/min; its sign is ignored) and fill fraction of the annulus.
ScrewEstimates screw_estimates(const ScrewGeometry& g, const BulkMaterial& m, double speed_rpm, double fill);

// CEMA trough loading as a fraction ("30A" -> 0.30); throws std::invalid_argument naming the classes.
double cema_loading_fraction(const std::string& loading_class);
// CEMA F_d of the standard screw diameter nearest to D (6 ... 60 in; clamped outside).
double cema_diameter_factor(double outer_diameter_m);

// summary.json blocks
io::JsonValue geometry_json(const ScrewGeometry& g);
io::JsonValue estimates_json(const ScrewEstimates& e);

}  // namespace augur::app
