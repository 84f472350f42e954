#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>

#include "tractor_coop_can/CanDriver.hpp"
#include "tractor_coop_can/FrameDecoder.hpp"
#include "tractor_coop_core/control/FollowerObservation.hpp"
#include "tractor_coop_core/control/RouteFollower.hpp"
#include "tractor_coop_core/coop/Observation.hpp"
#include "tractor_coop_core/planning/Trajectory.hpp"
#include "tractor_coop_nav/EmergencyStopLatch.hpp"
#include "tractor_coop_nav/SpeedSourceSelector.hpp"

namespace tractor_coop_nav {

/// Settings of one navigator, validated before anything is sent on the bus.
struct NavigatorOptions {
  std::string tractor_id;           ///< "rt1" | "rt2"
  std::uint8_t own_address = tractor_coop::can::kNavigatorAddress;  ///< J1939 source address
  std::uint8_t ecu_address = tractor_coop::can::kTractorEcuAddress;  ///< PDU1 destination
  double pose_timeout = 0.5;        ///< s without a pose estimate before the navigator holds the tractor
  double robot_speed_limit = 0.97;  ///< m/s, sent as the speed limit of every speed command
  SpeedSourceOptions speed_source;  ///< which of the ECU's speed reports is the speed (timeout)
  void validate() const;
};

/// What the navigator publishes about itself each cycle (ROS: TractorState).
struct NavigatorState {
  tractor_coop::Pose2 pose;            ///< latest estimate
  double speed = 0.0;                  ///< signed, m/s, from the ECU's speed report in use (speedSource())
  double curvature = 0.0;              ///< last commanded, 1/m
  int segment_index = -1;             ///< segment the navigator commands (leads the vehicle by the dead time)
  int vehicle_segment_index = -1;     ///< segment the vehicle itself is on (the observation's pass)
  /// What the cooperation needs (coop/Observation.hpp): vehicle view and prediction fields, built by
  /// tractor_coop::observeFollower exactly as in the batch simulator.
  tractor_coop::TractorObservation observation;
  int swath = -1;
  tractor_coop::TurnState turn_state = tractor_coop::kWorking;
  double d1 = 0.0;
  double lateral_error = 0.0;
  bool stopped = false;
  bool route_done = false;
  std::string status;
};

/// The navigator without ROS: pose estimates and cooperation commands in, ISO 11783-7 guidance and
/// speed commands out on the CAN driver, the route followed by RouteFollower. It never touches a
/// plant: the ECU (real, or the stub) is only reached through the bus.
class Navigator {
 public:
  /// `route` must outlive the navigator. Throws InvalidInput for bad options or route.
  Navigator(const NavigatorOptions& options, const tractor_coop::TractorRoute& route,
            const tractor_coop::VehicleParams& vehicle, const tractor_coop::TrackerParams& tracker,
            tractor_coop::can::CanDriver& bus);

  /// A base_link pose estimate taken at time `stamp` (s).
  void onPose(const tractor_coop::Pose2& estimate, double stamp);
  /// A command from the cooperation layer (or the link watchdog).
  void onCooperation(const tractor_coop::CooperationCommand& command);
  /// Holds the tractor for a local reason (GNSS degraded, ...) until released with "".
  void setLocalHold(const std::string& reason);
  /// Engages the emergency stop latch (EmergencyStopLatch): from the next tick the navigator
  /// commands standstill and sends Stop All Implement Operations "stop" (PGN 0xFD02) to the ECU,
  /// which brakes at once; nothing moves until resumeEmergencyStop().
  void emergencyStop(const std::string& source, const std::string& reason, double now);
  /// The explicit resume: true if released (the job continues where it was); false with `why`.
  bool resumeEmergencyStop(const std::string& source, std::string* why = nullptr);
  const EmergencyStopLatch& emergencyStopLatch() const { return estop_; }

  /// One control cycle at time `now` (s): reads the ECU's frames, computes and sends the commands.
  void tick(double now);
  /// The state as of `now` without a control step: reads the ECU's frames and takes the latest pose
  /// into state() (the follower as after the last tick). What the cooperation decides on when its
  /// command of this cycle is applied in this cycle's tick, as in the batch simulator (lock step).
  void observe(double now);

  const NavigatorState& state() const { return state_; }
  const tractor_coop::RouteFollower& follower() const { return follower_; }
  /// Frames received per PGN and sent per PGN (diagnostics and tests).
  const std::map<std::uint32_t, std::uint64_t>& receivedPerPgn() const { return rx_pgn_; }
  const std::map<std::uint32_t, std::uint64_t>& sentPerPgn() const { return tx_pgn_; }
  const tractor_coop::can::DecodeCounters& decodeCounters() const { return decoder_.counters(); }
  /// Time of the last frame from the ECU (s, tick clock); < 0 before the first.
  double lastEcuFrameTime() const { return last_ecu_frame_; }
  /// Which of the ECU's speed reports gives state().speed (machine selected, ground-based,
  /// wheel-based, in that order of preference, each while it reports).
  const SpeedSourceSelector& speedSource() const { return speed_source_; }

 private:
  void readBus();
  void send(const tractor_coop::can::IsoMessage& m);
  void updateState();

  NavigatorOptions options_;
  const tractor_coop::TractorRoute& route_;
  tractor_coop::RouteFollower follower_;
  std::vector<tractor_coop::RoutePassRef> passes_;  // pass contract per segment of route_
  double max_speed_;                                // m/s, min of vehicle and robot speed limit
  tractor_coop::CooperationCommand last_command_;   // last applied (speed setpoint and limit)
  std::optional<double> ecu_curvature_;             // 1/m, ECU's estimated curvature once received
  tractor_coop::can::CanDriver& bus_;
  tractor_coop::can::FrameDecoder decoder_;
  bool have_pose_ = false;
  tractor_coop::Pose2 estimate_;
  double pose_stamp_ = 0.0;
  double last_tick_ = 0.0;
  bool ticked_ = false;
  SpeedSourceSelector speed_source_;
  bool coop_stop_ = false;
  std::string coop_reason_;
  std::string local_hold_;
  EmergencyStopLatch estop_;
  bool sent_stop_ = false;               // last stop switch state sent (for the transition count)
  std::uint8_t stop_transitions_ = 0;    // permit -> stop transitions sent (PGN 0xFD02 byte 6)
  double last_ecu_frame_ = -1.0;
  double now_ = 0.0;                     // time of the tick being processed
  NavigatorState state_;
  std::map<std::uint32_t, std::uint64_t> rx_pgn_;
  std::map<std::uint32_t, std::uint64_t> tx_pgn_;
};

}  // namespace tractor_coop_nav
