#include "machine/protection.hpp"

#include <algorithm>
#include <cmath>

#include "machine/common.hpp"

namespace augur::machine {

void validate(const Protection& p) {
  if (p.overcurrent.enabled) {
    require_positive("overcurrent trip", "I_rated_A", p.overcurrent.I_rated_A);
    require_positive("overcurrent trip", "multiple", p.overcurrent.multiple);
    require_positive("overcurrent trip", "delay_s", p.overcurrent.delay_s, true);
  }
  if (p.thermal.enabled) {
    require_positive("thermal overload", "I_set_A", p.thermal.I_set_A);
    require_positive("thermal overload", "trip_class_s", p.thermal.trip_class_s);
    require_positive("thermal overload", "pickup", p.thermal.pickup);
    if (p.thermal.pickup >= 7.2) bad_drive_data("thermal overload", "pickup", p.thermal.pickup, "expected below 7.2");
    require_positive("thermal overload", "cooling_factor", p.thermal.cooling_factor, true);
  }
}

double thermal_capacity_A2s(const ThermalOverload& th) {
  return th.trip_class_s * (7.2 * 7.2 - th.pickup * th.pickup) * th.I_set_A * th.I_set_A;
}

double thermal_trip_time_s(const ThermalOverload& th, double I_A) {
  const double Ip = th.pickup * th.I_set_A;
  if (I_A <= Ip) return std::numeric_limits<double>::infinity();
  return thermal_capacity_A2s(th) / (I_A * I_A - Ip * Ip);
}

void protection_step(const Protection& p, ProtectionState& st, double I_A, double t_s, double dt_s) {
  const double I = std::abs(I_A);
  if (p.overcurrent.enabled) {
    if (I > p.overcurrent.multiple * p.overcurrent.I_rated_A) {
      st.time_over_s += dt_s;
      if (!st.tripped && st.time_over_s >= p.overcurrent.delay_s) {
        st.tripped = true;
        st.reason = "overcurrent";
        st.t_trip_s = t_s + dt_s;
      }
    } else {
      st.time_over_s = 0;
    }
  }
  if (p.thermal.enabled) {
    const double Ip = p.thermal.pickup * p.thermal.I_set_A;
    const double rate = I * I - Ip * Ip;
    const double th0 = st.i2t_A2s;
    st.i2t_A2s = std::max(0.0, th0 + (rate > 0 ? rate : p.thermal.cooling_factor * rate) * dt_s);
    const double C = thermal_capacity_A2s(p.thermal);
    if (!st.tripped && st.i2t_A2s >= C) {
      st.tripped = true;
      st.reason = "thermal overload";
      // the crossing inside the step (θ linear in it)
      st.t_trip_s = t_s + (rate > 0 ? std::clamp((C - th0) / rate, 0.0, dt_s) : dt_s);
    }
  }
}

void protection_reset(ProtectionState& st) {
  st.tripped = false;
  st.reason.clear();
  st.time_over_s = 0;
  st.t_trip_s = std::numeric_limits<double>::quiet_NaN();
}

}  // namespace augur::machine
