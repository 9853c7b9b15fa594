// Start-up and overload transients of a driven shaft, from the run's time series.
//
// Computed from series.csv (io::read_series_csv) after the run, so a resumed run reports the
// same figures.  Definitions (docs/output_schema.md, "transient"):
//   t_0        the drive start (drive.start_s, or the starter's start_s)
//   ω_ref      reference screw speed: the mean shaft speed over the steady window [t_w, end];
//              if the drive tripped or the shear pin broke during the run, the largest shaft
//              speed reached between t_0 and that moment instead
//   breakaway  the largest coupling (shaft) torque over [t_0, t_10], t_10 the first row after
//              t_0 with shaft speed ≥ 0.1 ω_ref: the torque that set the full screw moving
//   t_95       first row after t_0 with shaft speed ≥ 0.95 ω_ref; time_to_95pct_speed = t_95 − t_0
//   peaks      largest motor torque, current, coupling torque and load (−DEM) torque at t ≥ t_0
//   trip       the protection's own latch (time, reason), not a series row
//   limiter    shear pin: first row from which the coupling torque stays 0 to the end (broken);
//              slip clutch: first row with |T_c| ≥ 0.99 T_limit (row resolution)
// Speeds in rev/min as in the series; a time that never happens is NaN (null in JSON).
#pragma once

#include <string>

#include "io/run_output.hpp"

namespace augur::app {

struct TransientInputs {
  double t_start_s = 0;          // t_0
  double window_start_s = 0;     // t_w (steady window of the summary)
  double limiter_limit_Nm = 0;   // 0: no torque limiter
  bool limiter_is_shear_pin = false;
  bool limiter_broken = false;   // the train's latch
  double limiter_slip_rad = 0;   // slip clutch: angle slipped in all
  bool tripped = false;          // the protection's latch
  double t_trip_s = 0;
  std::string trip_reason;
};

struct TransientMetrics {
  double reference_speed_rpm = 0;
  double breakaway_torque_Nm = 0;       // coupling torque, max over [t_0, t_10]
  double breakaway_load_torque_Nm = 0;  // −DEM torque on the shaft, max over [t_0, t_10]
  double breakaway_time_s = 0;          // t_10 − t_0 (NaN: never reached 10 %)
  double time_to_95pct_speed_s = 0;     // t_95 − t_0 (NaN: never)
  double peak_motor_torque_Nm = 0;
  double peak_current_A = 0;
  double peak_shaft_torque_Nm = 0;      // coupling torque
  double peak_load_torque_Nm = 0;       // −DEM torque
  double peak_shaft_torque_time_s = 0;
  bool tripped = false;
  double trip_time_s = 0;               // absolute (NaN: no trip)
  double time_to_trip_s = 0;            // from t_0
  std::string trip_reason;
  bool limiter_present = false;
  bool limiter_broken = false;
  double limiter_time_s = 0;            // absolute (NaN: did not break or slip)
  double time_to_limiter_s = 0;         // from t_0
  double limiter_slip_rad = 0;
};

// Throws std::runtime_error if the table lacks the machine columns.
TransientMetrics transient_metrics(const io::SeriesTable& t, const TransientInputs& in);
io::JsonValue transient_json(const TransientMetrics& m);

}  // namespace augur::app
