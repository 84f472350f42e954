#include "tractor_coop_core/common/Validate.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>

namespace tractor_coop {

std::string formatValue(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.17g", value);
  // Prefer the shortest representation that round-trips.
  for (int prec = 1; prec <= 17; ++prec) {
    char shorter[64];
    std::snprintf(shorter, sizeof(shorter), "%.*g", prec, value);
    // Exponent form only for very small or large magnitudes ("20", not "2e+01").
    const bool plain_range = std::fabs(value) >= 1e-4 && std::fabs(value) < 1e15;
    if (plain_range && std::strchr(shorter, 'e') != nullptr) continue;
    if (std::strtod(shorter, nullptr) == value) return shorter;
  }
  return buf;
}

void failInput(const std::string& name, const std::string& value, const std::string& why) {
  throw InvalidInput(name + " = " + value + ": " + why);
}

double requireFinite(const std::string& name, double value) {
  if (!std::isfinite(value)) failInput(name, formatValue(value), "must be a finite number");
  return value;
}

double requirePositive(const std::string& name, double value) {
  requireFinite(name, value);
  if (!(value > 0.0)) failInput(name, formatValue(value), "must be > 0");
  return value;
}

double requireNonNegative(const std::string& name, double value) {
  requireFinite(name, value);
  if (value < 0.0) failInput(name, formatValue(value), "must be >= 0");
  return value;
}

double requireInRange(const std::string& name, double value, double lo, double hi) {
  requireFinite(name, value);
  if (value < lo || value > hi) {
    failInput(name, formatValue(value),
              "must be in [" + formatValue(lo) + ", " + formatValue(hi) + "]");
  }
  return value;
}

}  // namespace tractor_coop
