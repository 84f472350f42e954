#include "tractor_coop_core/safety/TractorFootprint.hpp"

#include <cmath>

#include "tractor_coop_core/common/Validate.hpp"

namespace tractor_coop {

bool TractorFootprint::isValid() const {
  // Written so that NaN fails every comparison; the sum check also rejects inf.
  return l_width > 0.0 && std::isfinite(l_width) && l_front >= 0.0 && std::isfinite(l_front) && l_rear >= 0.0 &&
         std::isfinite(l_rear) && l_front + l_rear > 0.0;
}

void TractorFootprint::validate(const std::string& name) const {
  const std::string prefix = name.empty() ? "" : name + ".";
  requirePositive(prefix + "l_width", l_width);
  requireNonNegative(prefix + "l_front", l_front);
  requireNonNegative(prefix + "l_rear", l_rear);
  if (!(l_front + l_rear > 0.0)) {
    failInput(prefix + "l_front + " + prefix + "l_rear", formatValue(l_front + l_rear), "must be > 0 (zone has no length)");
  }
}

TractorFootprint TractorFootprint::fromYaml(const YamlReader& r) {
  TractorFootprint fp;
  fp.l_width = r.getDouble("l_width");
  fp.l_front = r.getDouble("l_front");
  fp.l_rear = r.getDouble("l_rear");
  fp.validate(r.path());
  return fp;
}

}  // namespace tractor_coop
