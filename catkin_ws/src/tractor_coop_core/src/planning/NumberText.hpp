#pragma once

#include <charconv>
#include <cmath>
#include <string>
#include <system_error>

namespace tractor_coop {
namespace planning_detail {

/// Shortest text that reads back as exactly `v` (std::to_chars), without exponent for ordinary
/// magnitudes ("20", not "2e+01" as common's formatValue gives); used in messages and plan YAML.
inline std::string numText(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  char buf[64];
  const bool plain = v == 0.0 || (std::abs(v) >= 1e-4 && std::abs(v) < 1e15);
  const auto res = plain ? std::to_chars(buf, buf + sizeof(buf), v, std::chars_format::fixed)
                         : std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, res.ptr);
}

}  // namespace planning_detail
}  // namespace tractor_coop
