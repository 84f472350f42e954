#include "tractor_coop_nav/EmergencyStopLatch.hpp"

#include <cstdio>

namespace tractor_coop_nav {

void EmergencyStopLatch::engage(const std::string& source, const std::string& reason, double now) {
  if (engaged_) return;  // repeated e-stops are harmless; the first one is what the operator sees
  engaged_ = true;
  source_ = source;
  reason_ = reason;
  engaged_at_ = now;
  ++engagements_;
}

void EmergencyStopLatch::busStopSwitch(std::uint8_t address, bool stop, double now) {
  bus_stop_[address] = stop;
  if (stop) {
    char name[16];
    std::snprintf(name, sizeof(name), "CAN 0x%02X", address);
    engage(name, "stop switch on the bus", now);
  }
}

bool EmergencyStopLatch::resume(const std::string& source, std::string* why) {
  if (!engaged_) {
    if (why) *why = "not engaged";
    return false;
  }
  const std::string in_force = busStopSources();
  if (!in_force.empty()) {
    if (why) *why = "refused: the stop switch of " + in_force + " on the CAN bus is still in force";
    return false;
  }
  (void)source;
  engaged_ = false;
  source_.clear();
  reason_.clear();
  ++resumes_;
  return true;
}

std::string EmergencyStopLatch::busStopSources() const {
  std::string out;
  for (const auto& [address, stop] : bus_stop_) {
    if (!stop) continue;
    char name[8];
    std::snprintf(name, sizeof(name), "0x%02X", address);
    out += (out.empty() ? "" : " ") + std::string(name);
  }
  return out;
}

std::string EmergencyStopLatch::holdText() const {
  return "emergency stop (" + source_ + (reason_.empty() ? "" : ": " + reason_) + ")";
}

}  // namespace tractor_coop_nav
