#include "machine/common.hpp"

#include <sstream>

namespace augur::machine {

void bad_drive_data(const std::string& part, const std::string& field, double value,
                    const std::string& expected) {
  std::ostringstream os;
  os.precision(6);
  os << part << ": " << field << " = " << value << ": " << expected;
  throw DriveError(os.str(), field);
}

void require_positive(const std::string& part, const std::string& field, double value, bool allow_zero) {
  if (!std::isfinite(value)) bad_drive_data(part, field, value, "expected a finite number");
  if (allow_zero ? value < 0 : value <= 0)
    bad_drive_data(part, field, value, allow_zero ? "expected a value >= 0" : "expected a value > 0");
}

}  // namespace augur::machine
