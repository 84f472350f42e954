#include "tractor_coop_core/safety/SafetyModel.hpp"

#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_core/safety/CircleZone.hpp"
#include "tractor_coop_core/safety/RectangleZone.hpp"

namespace tractor_coop {

SafetyModel parseSafetyModel(const std::string& name, const std::string& param) {
  if (name == "circle") return SafetyModel::Circle;
  if (name == "rectangle") return SafetyModel::Rectangle;
  failInput(param, name.empty() ? "\"\"" : name, "must be \"circle\" or \"rectangle\"");
}

std::string toString(SafetyModel m) {
  switch (m) {
    case SafetyModel::Circle:
      return "circle";
    case SafetyModel::Rectangle:
      return "rectangle";
  }
  failInput("safety model", std::to_string(static_cast<int>(m)), "is not a SafetyModel value");
}

double zoneDistance(SafetyModel m, const Pose2& a, const TractorFootprint& fa, const Pose2& b,
                    const TractorFootprint& fb) {
  switch (m) {
    case SafetyModel::Circle:
      return circleZoneDistance(a, fa, b, fb);
    case SafetyModel::Rectangle:
      return rectangleZoneDistance(a, fa, b, fb);
  }
  failInput("safety model", std::to_string(static_cast<int>(m)), "is not a SafetyModel value");
}

}  // namespace tractor_coop
