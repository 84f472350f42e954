#pragma once

#include <linux/can.h>

#include <algorithm>
#include <cstdint>
#include <functional>
#include <map>
#include <string>

#include "tractor_coop_can/CanDriver.hpp"
#include "tractor_coop_can/FrameDecoder.hpp"
#include "tractor_coop_can/IsoMessages.hpp"
#include "tractor_coop_core/vehicle/VehiclePlant.hpp"

namespace tractor_coop {
namespace can {

/// Settings of the simulated tractor ECU.
struct EcuStubOptions {
  std::uint8_t ecu_address = kTractorEcuAddress;       ///< own source address
  std::uint8_t navigator_address = kNavigatorAddress;  ///< the only accepted command source
  /// ISO 11783-7 receivers treat a command as lost after about 300 ms: the ECU then stops.
  double command_timeout = 0.3;  ///< s
  double status_period = 0.1;    ///< Machine Info, the speed reports, function status, s
  /// The speed reports broadcast every status_period, as a tractor ECU does (ISO 11783-7). By
  /// default the Machine Selected Speed and the Wheel-based Speed: the simulated tractor has wheel
  /// sensors and no radar (the plant has no wheel slip, so a radar would measure the same speed).
  bool send_machine_selected_speed = true;  ///< PGN 0xF022, source: ground-based with a radar, else wheel-based
  bool send_ground_based_speed = false;     ///< PGN 0xFE49, a tractor with a radar
  bool send_wheel_based_speed = true;       ///< PGN 0xFE48

  /// Throws InvalidInput naming `name`.<field>: timeouts and periods > 0, addresses distinct and
  /// not 0xFE / 0xFF, at least one speed report (the navigator's speed comes from them).
  void validate(const std::string& name) const;
};

/// The tractor ECU in simulation: takes the navigator's CAN commands off a bus, drives a
/// VehiclePlant with them, and reports back over the same bus, so the navigator runs unchanged
/// against simulation or a real tractor. Commands: Guidance System Command (curvature, applied
/// while "intended to steer", otherwise wheels straight), Machine Selected Speed Command (speed
/// setpoint, clamped to its limit, signed by its direction), tractor function command (shuttle,
/// PTO, hitch, gear, engine speed, engine stop, brake). Malformed frames and frames from other
/// sources are rejected and counted (counters()), never applied. Stops the tractor (plant
/// emergency stop) while either command is missing or older than command_timeout, while the
/// brake is commanded on and while the engine is stopped; it drives again as soon as both commands
/// are fresh and nothing else holds it. Emergency stop: a Stop All Implement Operations frame
/// (PGN 0xFD02) saying stop, from any source, latches the stop (brakes at max_decel, bypassing the
/// dead time) until the navigator sends "permit" while no source's stop is in force any more.
/// Time is the plant's own clock, so runs are deterministic.
class EcuStub {
 public:
  /// `bus` and `plant` must outlive the stub; `bus` must be open. Throws InvalidInput for bad options.
  EcuStub(CanDriver& bus, VehiclePlant& plant, EcuStubOptions options);

  /// One ECU cycle of `dt` s (> 0): reads every pending frame, applies the valid commands, checks
  /// for command loss, advances the plant, and sends the status messages when they are due.
  void step(double dt);

  /// Called with every frame received or sent (e.g. a CandumpLogger).
  void setFrameTap(std::function<void(const can_frame&)> tap) { tap_ = std::move(tap); }

  /// True while a guidance or speed command is missing or older than command_timeout.
  bool commandsLost() const { return lost_; }
  /// True while the ECU holds the tractor (commands lost, brake on, engine stopped).
  bool holding() const { return holding_; }
  /// True while the emergency stop latch holds the tractor (see the class comment).
  bool emergencyStopped() const { return estop_; }
  /// Source address of the stop frame that engaged the latch (valid while emergencyStopped()).
  std::uint8_t emergencyStopSource() const { return estop_source_; }
  /// Why the ECU holds: "emergency stop", "commands lost", "brake on", "engine stopped" ("" while driving).
  std::string holdReason() const;
  /// Plant time of the newest valid navigator command, s; < 0 before the first.
  double lastValidCommandTime() const { return std::max(last_guidance_, last_speed_); }
  /// Received frames: accepted and rejected by reason.
  const DecodeCounters& counters() const { return decoder_.counters(); }
  /// Current state of the switched functions (PTO, hitch, ...), as last commanded.
  const TractorFunctions& functions() const { return functions_; }
  double curvatureCommand() const { return curvature_cmd_; }  ///< 1/m, REP 103, as applied
  double speedCommand() const { return speed_cmd_; }          ///< m/s, signed, as applied
  /// Status cycles sent (each: Machine Info, the enabled speed reports, function status).
  std::uint64_t statusCyclesSent() const { return status_cycles_; }

 private:
  void apply(const IsoMessage& message, std::uint8_t source, double now);
  void applyStopSwitch(const StopAllImplementOperations& m, std::uint8_t source);
  void sendStatus();
  void send(const IsoMessage& message);

  CanDriver& bus_;
  VehiclePlant& plant_;
  EcuStubOptions options_;
  FrameDecoder decoder_;
  std::function<void(const can_frame&)> tap_;
  TractorFunctions functions_;
  double curvature_cmd_ = 0.0;
  double speed_cmd_ = 0.0;
  bool speed_limited_ = false;  ///< the commanded speed is above the plant's max_speed
  double last_guidance_ = -1.0;  ///< plant time of the last valid command, < 0 = never
  double last_speed_ = -1.0;
  double next_status_ = 0.0;
  bool lost_ = true;
  bool holding_ = true;
  bool reverse_ = false;  ///< last direction of travel, reported while standing
  struct StopSwitch {
    bool stop = false;             ///< this source's stop is in force
    std::uint8_t transitions = 0;  ///< its last transition count
  };
  std::map<std::uint8_t, StopSwitch> stop_switches_;  ///< per source address
  bool estop_ = false;
  std::uint8_t estop_source_ = 0;
  std::uint64_t status_cycles_ = 0;
};

}  // namespace can
}  // namespace tractor_coop
