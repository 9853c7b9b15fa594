#include "app/transient.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace augur::app {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

std::size_t need(const io::SeriesTable& t, const char* name) {
  const std::size_t i = t.column(name);
  if (i >= t.names.size()) throw std::runtime_error(std::string("series.csv has no column ") + name);
  return i;
}

}  // namespace

TransientMetrics transient_metrics(const io::SeriesTable& t, const TransientInputs& in) {
  const std::size_t it = need(t, "time_s"), iw = need(t, "shaft_speed_rpm"), imt = need(t, "motor_torque_Nm"),
                    ict = need(t, "coupling_torque_Nm"), idem = need(t, "shaft_torque_dem_Nm"),
                    icur = need(t, "motor_current_A");
  TransientMetrics m;
  m.tripped = in.tripped;
  m.trip_reason = in.trip_reason;
  m.trip_time_s = in.tripped ? in.t_trip_s : kNaN;
  m.time_to_trip_s = m.trip_time_s - in.t_start_s;
  m.limiter_present = in.limiter_limit_Nm > 0;
  m.limiter_broken = in.limiter_broken;
  m.limiter_slip_rad = in.limiter_slip_rad;
  m.limiter_time_s = kNaN;

  // reference speed: steady-window mean, or the largest speed if the drive was lost before it
  double lost_s = std::numeric_limits<double>::infinity();  // the drive was lost (trip or pin)
  if (in.tripped) lost_s = in.t_trip_s;

  // limiter event (row resolution)
  if (m.limiter_present) {
    if (in.limiter_is_shear_pin && in.limiter_broken) {
      for (std::size_t k = t.rows.size(); k-- > 0;) {
        if (t.rows[k][ict] != 0) break;
        m.limiter_time_s = t.rows[k][it];
      }
    } else if (!in.limiter_is_shear_pin) {
      for (const auto& r : t.rows)
        if (std::abs(r[ict]) >= 0.99 * in.limiter_limit_Nm) {
          m.limiter_time_s = r[it];
          break;
        }
    }
    if (in.limiter_broken && std::isfinite(m.limiter_time_s)) lost_s = std::min(lost_s, m.limiter_time_s);
  }
  double sum = 0, top = 0;
  long n = 0;
  for (const auto& r : t.rows) {
    if (r[it] < in.t_start_s) continue;
    if (r[it] <= lost_s) top = std::max(top, r[iw]);
    if (r[it] >= in.window_start_s) sum += r[iw], ++n;
  }
  m.reference_speed_rpm = (std::isfinite(lost_s) || n == 0) ? top : sum / static_cast<double>(n);

  // breakaway, time to speed, peaks
  const double w10 = 0.1 * m.reference_speed_rpm, w95 = 0.95 * m.reference_speed_rpm;
  double t10 = kNaN, t95 = kNaN;
  m.peak_shaft_torque_time_s = kNaN;
  double peak_shaft = -std::numeric_limits<double>::infinity();
  for (const auto& r : t.rows) {
    if (r[it] < in.t_start_s) continue;
    if (std::isnan(t10)) {
      m.breakaway_torque_Nm = std::max(m.breakaway_torque_Nm, r[ict]);
      m.breakaway_load_torque_Nm = std::max(m.breakaway_load_torque_Nm, -r[idem]);
      if (m.reference_speed_rpm > 0 && r[iw] >= w10) t10 = r[it];
    }
    if (std::isnan(t95) && m.reference_speed_rpm > 0 && r[iw] >= w95) t95 = r[it];
    m.peak_motor_torque_Nm = std::max(m.peak_motor_torque_Nm, r[imt]);
    m.peak_current_A = std::max(m.peak_current_A, r[icur]);
    m.peak_load_torque_Nm = std::max(m.peak_load_torque_Nm, -r[idem]);
    if (r[ict] > peak_shaft) peak_shaft = r[ict], m.peak_shaft_torque_time_s = r[it];
  }
  m.peak_shaft_torque_Nm = std::max(0.0, peak_shaft);
  m.breakaway_time_s = t10 - in.t_start_s;
  m.time_to_95pct_speed_s = t95 - in.t_start_s;
  m.time_to_limiter_s = m.limiter_time_s - in.t_start_s;
  return m;
}

io::JsonValue transient_json(const TransientMetrics& m) {
  return io::JsonValue::Object{{"reference_speed_rpm", m.reference_speed_rpm},
                               {"breakaway_torque_Nm", m.breakaway_torque_Nm},
                               {"breakaway_load_torque_Nm", m.breakaway_load_torque_Nm},
                               {"breakaway_time_s", m.breakaway_time_s},
                               {"time_to_95pct_speed_s", m.time_to_95pct_speed_s},
                               {"peak_motor_torque_Nm", m.peak_motor_torque_Nm},
                               {"peak_current_A", m.peak_current_A},
                               {"peak_shaft_torque_Nm", m.peak_shaft_torque_Nm},
                               {"peak_shaft_torque_time_s", m.peak_shaft_torque_time_s},
                               {"peak_load_torque_Nm", m.peak_load_torque_Nm},
                               {"tripped", m.tripped},
                               {"trip_time_s", m.trip_time_s},
                               {"time_to_trip_s", m.time_to_trip_s},
                               {"trip_reason", m.tripped ? io::JsonValue(m.trip_reason) : io::JsonValue(nullptr)},
                               {"limiter", m.limiter_present},
                               {"limiter_broken", m.limiter_broken},
                               {"limiter_time_s", m.limiter_time_s},
                               {"time_to_limiter_s", m.time_to_limiter_s},
                               {"limiter_slip_rad", m.limiter_slip_rad}};
}

}  // namespace augur::app
