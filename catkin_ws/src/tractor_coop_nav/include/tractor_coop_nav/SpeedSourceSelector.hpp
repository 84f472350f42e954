#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include "tractor_coop_can/IsoMessages.hpp"

namespace tractor_coop_nav {

/// The tractor ECU's speed reports in ISO 11783-7's order of preference: the Machine Selected
/// Speed (the ECU's own choice of its best sensor), then the Ground-based Speed (radar, no wheel
/// slip), then the Wheel-based Speed. kNone: none of them is present.
enum class SpeedSource : std::uint8_t { kMachineSelected = 0, kGroundBased = 1, kWheelBased = 2, kNone = 3 };
constexpr std::size_t kSpeedSourceCount = 3;  ///< the real sources, kNone excluded

/// "machine_selected", "ground_based", "wheel_based", "none" (diagnostics, logs).
const char* speedSourceName(SpeedSource source);

/// Settings of the speed source choice.
struct SpeedSourceOptions {
  /// A source counts as present while its newest sample is at most this old (s): 3 periods of the
  /// 100 ms ISO 11783-7 broadcast, as AgIsoStack++'s speed interface times its sources out.
  double timeout = 0.3;
  /// Throws InvalidInput naming `name`.timeout unless it is in (0, 10] s.
  void validate(const std::string& name) const;
};

/// Chooses the navigator's speed among the ECU's speed reports (ROS-free policy). Samples come in
/// with offer(); update() picks the most preferred source that is present, falling back down the
/// order while a source is silent for more than `timeout`, and back up as soon as a preferred one
/// reports again. A sample whose direction is "error" or "not available" cannot be given a sign: it
/// is refused (counted), so it neither moves the speed nor keeps its source present.
class SpeedSourceSelector {
 public:
  /// Throws InvalidInput for bad options.
  explicit SpeedSourceSelector(const SpeedSourceOptions& options = {});

  /// A speed report from `source` (not kNone) received at time `now` (s). False if refused.
  bool offer(SpeedSource source, const tractor_coop::can::SpeedDistance& report, double now);

  /// Chooses the source at time `now` (s); call after the reports of a cycle were offered.
  void update(double now);

  /// The source in use since the last update(); kNone before any report or while all are silent.
  SpeedSource current() const { return current_; }
  /// Signed speed of the source in use (m/s, REP 103: < 0 reversing). While no source is present
  /// it keeps the last value it had (a tractor whose reports stop is not known to have stopped);
  /// 0 before the first report.
  double speed() const { return speed_; }
  /// Times the source in use changed (kNone included), for diagnostics.
  std::uint64_t switches() const { return switches_; }
  /// Accepted and refused samples of `source` (not kNone).
  std::uint64_t accepted(SpeedSource source) const;
  std::uint64_t refused(SpeedSource source) const;
  /// Age at `now` of the newest accepted sample of `source` (s); < 0 before the first.
  double age(SpeedSource source, double now) const;
  const SpeedSourceOptions& options() const { return options_; }
  /// (name, value) rows for a diagnostics status at time `now`: "speed source" (the name of
  /// current()), "speed source switches", and per source "speed <name> age s" (-1 before its first
  /// report) and "speed <name> refused".
  std::vector<std::pair<std::string, std::string>> diagnosticRows(double now) const;

 private:
  struct Channel {
    double stamp = -1.0;  ///< time of the newest accepted sample, < 0 = none yet
    double speed = 0.0;   ///< its signed speed
    std::uint64_t accepted = 0;
    std::uint64_t refused = 0;
  };
  const Channel& channel(SpeedSource source) const;

  SpeedSourceOptions options_;
  std::array<Channel, kSpeedSourceCount> channels_{};
  SpeedSource current_ = SpeedSource::kNone;
  double speed_ = 0.0;
  std::uint64_t switches_ = 0;
};

}  // namespace tractor_coop_nav
