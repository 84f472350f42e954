#pragma once

#include <stdexcept>
#include <string>

namespace tractor_coop {

/// The one error type for bad inputs and configuration in the core. The message always names the
/// offending input (parameter name) and its value, so a node can print it as is and exit.
class InvalidInput : public std::invalid_argument {
 public:
  explicit InvalidInput(const std::string& what) : std::invalid_argument(what) {}
};

/// Formats a double for error messages (shortest round-trip form, "nan", "inf").
std::string formatValue(double value);

/// Throws InvalidInput("<name> = <value>: <why>").
[[noreturn]] void failInput(const std::string& name, const std::string& value, const std::string& why);

/// Each returns the value unchanged or throws InvalidInput naming `name` and the value.
double requireFinite(const std::string& name, double value);
double requirePositive(const std::string& name, double value);     ///< finite and > 0
double requireNonNegative(const std::string& name, double value);  ///< finite and >= 0
double requireInRange(const std::string& name, double value, double lo, double hi);  ///< [lo, hi]

}  // namespace tractor_coop
