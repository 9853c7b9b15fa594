// Shared pieces of the drive-train models: the error type, unit conversions and the
// smooth sign used by every friction-like term.
#pragma once

#include <cmath>
#include <numbers>
#include <stdexcept>
#include <string>
#include <utility>

namespace augur::machine {

// Bad drive-train data.  The message names the part, the field, the value and what is
// expected; the application maps it to exit code 2.
class DriveError : public std::invalid_argument {
 public:
  explicit DriveError(const std::string& what, std::string field = "") : std::invalid_argument(what), field_(std::move(field)) {}
  const std::string& field() const { return field_; }  // the parameter at fault ("" when no single one is)

 private:
  std::string field_;
};

inline constexpr double kPi = std::numbers::pi;
inline constexpr double kSqrt3 = std::numbers::sqrt3;

inline constexpr double rpm_to_rad_s(double rpm) { return rpm * kPi / 30.0; }
inline constexpr double rad_s_to_rpm(double omega) { return omega * 30.0 / kPi; }

// Regularised sign: tanh(x / x_reg), 0 at 0, ±1 well away from it; x_reg <= 0 gives the
// discontinuous sign (with sign(0) = 0).  Keeps Coulomb-type terms smooth for an
// explicit integrator: below |x| ~ x_reg the term behaves like a stiff viscous one.
inline double smooth_sign(double x, double x_reg) {
  if (x_reg > 0) return std::tanh(x / x_reg);
  return (x > 0) ? 1.0 : (x < 0 ? -1.0 : 0.0);
}

// "part: field = value: expected" and throw DriveError.
[[noreturn]] void bad_drive_data(const std::string& part, const std::string& field, double value,
                                 const std::string& expected);
// Throws unless value is finite and > 0 (or >= 0 with allow_zero).
void require_positive(const std::string& part, const std::string& field, double value,
                      bool allow_zero = false);

}  // namespace augur::machine
