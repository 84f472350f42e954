#pragma once

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>

namespace tractor_coop {
namespace planning_detail {

/// Shortest text that reads back as exactly `v`, without exponent for ordinary magnitudes
/// ("20", not "2e+01" as common's formatValue gives); used in messages and plan YAML.
inline std::string numText(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  const bool plain = v == 0.0 || (std::abs(v) >= 1e-4 && std::abs(v) < 1e15);
  for (int prec = 1; prec <= 17; ++prec) {
    std::snprintf(buf, sizeof(buf), "%.*g", prec, v);
    if (plain && std::strchr(buf, 'e') != nullptr) continue;
    if (std::strtod(buf, nullptr) == v) return buf;
  }
  std::snprintf(buf, sizeof(buf), "%.17g", v);
  return buf;
}

}  // namespace planning_detail
}  // namespace tractor_coop
