#include "tractor_coop_core/safety/TractorFootprint.hpp"

#include <cmath>

#include "InputChecks.hpp"
#include "tractor_coop_core/common/Validate.hpp"

namespace tractor_coop {

bool TractorFootprint::isValid() const { return safety_detail::footprintOk(*this); }

void TractorFootprint::validate(const std::string& name) const {
  const std::string prefix = name.empty() ? "" : name + ".";
  requirePositive(prefix + "l_width", l_width);
  requireNonNegative(prefix + "l_front", l_front);
  requireNonNegative(prefix + "l_rear", l_rear);
  if (!(l_front + l_rear > 0.0)) {
    failInput(prefix + "l_front + " + prefix + "l_rear", formatValue(l_front + l_rear), "must be > 0 (zone has no length)");
  }
  // Eq. 3-12 measure the zone's front edge from base_link (the rear axle): l_front = 0 would leave
  // the whole tractor ahead of its rear axle, engine and front wheels, outside its own zone.
  if (!(l_front > 0.0)) {
    failInput(prefix + "l_front", formatValue(l_front),
              "must be > 0 (the zone must reach beyond the tractor's front, measured from the rear axle)");
  }
}

TractorFootprint TractorFootprint::fromYaml(const YamlReader& r) {
  TractorFootprint fp;
  // A zone around one tractor: wider than a tractor with duals, shorter than a tractor with a
  // trailed implement (docs/simulator.md, "Parameter ranges").
  fp.l_width = r.getDoubleIn("l_width", 0.5, 10.0);
  fp.l_front = r.getDoubleIn("l_front", 0.0, 20.0);
  fp.l_rear = r.getDoubleIn("l_rear", 0.0, 20.0);
  fp.validate(r.path());
  return fp;
}

namespace safety_detail {

void failPose(const char* name, const Pose2& p) {
  const std::string n(name);
  requireFinite(n + ".x", p.x);
  requireFinite(n + ".y", p.y);
  requireFinite(n + ".yaw", p.yaw);
  failInput(n, "?", "failPose called with a finite pose");  // unreachable when used as intended
}

void failFootprint(const char* name, const TractorFootprint& fp) {
  fp.validate(name);
  failInput(name, "?", "failFootprint called with a valid footprint");  // unreachable when used as intended
}

}  // namespace safety_detail

}  // namespace tractor_coop
