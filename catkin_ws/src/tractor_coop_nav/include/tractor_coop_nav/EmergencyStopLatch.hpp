#pragma once

#include <cstdint>
#include <map>
#include <string>

namespace tractor_coop_nav {

/// The navigator's emergency stop: a latch, not a pulse. engage() (the operator's e-stop topic, the
/// peer tractor through the link) and a stop frame on the CAN bus (busStopSwitch(), PGN 0xFD02 from
/// any control function, e.g. a physical e-stop ECU) set it; only an explicit resume() clears it,
/// and only while no bus source's stop is still in force. Silence never clears it. ROS-free.
class EmergencyStopLatch {
 public:
  /// Engages (again) at time `now` (s); the first engagement's source and reason are kept.
  void engage(const std::string& source, const std::string& reason, double now);
  /// The stop switch state last sent by CAN source `address`: stop engages the latch; a release
  /// only clears that source's "in force" mark, it never resumes.
  void busStopSwitch(std::uint8_t address, bool stop, double now);
  /// Explicit resume. Returns true if the latch was released; false (with `why`) when it was not
  /// engaged (nothing to do, not counted) or a bus stop is still in force (refused, stays engaged).
  bool resume(const std::string& source, std::string* why = nullptr);

  bool engaged() const { return engaged_; }
  const std::string& source() const { return source_; }    ///< who engaged it ("" while released)
  const std::string& reason() const { return reason_; }
  double engagedAt() const { return engaged_at_; }         ///< s; meaningful while engaged()
  std::uint32_t engagements() const { return engagements_; }
  std::uint32_t resumes() const { return resumes_; }       ///< explicit resumes accepted
  /// CAN sources whose stop is in force, as "0x2A 0x80" ("" for none).
  std::string busStopSources() const;
  /// The navigator's hold text: "emergency stop (<source>[: <reason>])".
  std::string holdText() const;

 private:
  bool engaged_ = false;
  std::string source_;
  std::string reason_;
  double engaged_at_ = 0.0;
  std::uint32_t engagements_ = 0;
  std::uint32_t resumes_ = 0;
  std::map<std::uint8_t, bool> bus_stop_;  // per CAN source: its stop is in force
};

}  // namespace tractor_coop_nav
