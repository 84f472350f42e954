#include "tractor_coop_nav/SpeedSourceSelector.hpp"

#include <cstdio>

#include "tractor_coop_core/common/Validate.hpp"

namespace tractor_coop_nav {

namespace can = tractor_coop::can;

const char* speedSourceName(SpeedSource source) {
  switch (source) {
    case SpeedSource::kMachineSelected: return "machine_selected";
    case SpeedSource::kGroundBased: return "ground_based";
    case SpeedSource::kWheelBased: return "wheel_based";
    case SpeedSource::kNone: return "none";
  }
  return "none";
}

void SpeedSourceOptions::validate(const std::string& name) const {
  tractor_coop::requireInRange(name + ".timeout", timeout, 1e-3, 10.0);
}

namespace {
SpeedSourceOptions validated(const SpeedSourceOptions& o) {
  o.validate("speed_source");
  return o;
}
std::size_t indexOf(SpeedSource source) {
  if (source == SpeedSource::kNone) tractor_coop::failInput("speed source", "none", "is no source of samples");
  return static_cast<std::size_t>(source);
}
}  // namespace

SpeedSourceSelector::SpeedSourceSelector(const SpeedSourceOptions& options) : options_(validated(options)) {}

const SpeedSourceSelector::Channel& SpeedSourceSelector::channel(SpeedSource source) const {
  return channels_[indexOf(source)];
}

bool SpeedSourceSelector::offer(SpeedSource source, const can::SpeedDistance& report, double now) {
  Channel& c = channels_[indexOf(source)];
  if (report.direction != can::MachineDirection::kForward && report.direction != can::MachineDirection::kReverse) {
    ++c.refused;
    return false;
  }
  c.stamp = now;
  c.speed = report.direction == can::MachineDirection::kReverse ? -report.speed : report.speed;
  ++c.accepted;
  return true;
}

void SpeedSourceSelector::update(double now) {
  SpeedSource chosen = SpeedSource::kNone;
  for (std::size_t i = 0; i < kSpeedSourceCount; ++i) {
    const Channel& c = channels_[i];
    // 1 us slack: stamps are sums of control periods, 0.1 * 3 is 0.30000000000000004.
    if (c.stamp >= 0.0 && now - c.stamp <= options_.timeout + 1e-6) {
      chosen = static_cast<SpeedSource>(i);
      break;
    }
  }
  if (chosen != current_) ++switches_;
  current_ = chosen;
  if (chosen != SpeedSource::kNone) speed_ = channels_[static_cast<std::size_t>(chosen)].speed;
}

std::uint64_t SpeedSourceSelector::accepted(SpeedSource source) const { return channel(source).accepted; }
std::uint64_t SpeedSourceSelector::refused(SpeedSource source) const { return channel(source).refused; }

double SpeedSourceSelector::age(SpeedSource source, double now) const {
  const Channel& c = channel(source);
  return c.stamp < 0.0 ? -1.0 : now - c.stamp;
}

std::vector<std::pair<std::string, std::string>> SpeedSourceSelector::diagnosticRows(double now) const {
  std::vector<std::pair<std::string, std::string>> rows{{"speed source", speedSourceName(current_)},
                                                        {"speed source switches", std::to_string(switches_)}};
  for (std::size_t i = 0; i < kSpeedSourceCount; ++i) {
    const auto source = static_cast<SpeedSource>(i);
    const std::string name = speedSourceName(source);
    char age[32];
    std::snprintf(age, sizeof(age), "%.3f", this->age(source, now));
    rows.emplace_back("speed " + name + " age s", age);
    rows.emplace_back("speed " + name + " refused", std::to_string(channels_[i].refused));
  }
  return rows;
}

}  // namespace tractor_coop_nav
