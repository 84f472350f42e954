#include "tractor_coop_nav/Navigator.hpp"

#include <algorithm>
#include <cmath>
#include <variant>

#include "tractor_coop_can/IsoMessages.hpp"
#include "tractor_coop_core/common/Validate.hpp"

namespace tractor_coop_nav {

using namespace tractor_coop;
namespace can = tractor_coop::can;

void NavigatorOptions::validate() const {
  if (tractor_id.empty()) failInput("~tractor_id", "\"\"", "must name the tractor (rt1, rt2)");
  if (own_address == ecu_address)
    failInput("~own_address", std::to_string(own_address), "must differ from ~ecu_address");
  if (own_address > 0xFD) failInput("~own_address", std::to_string(own_address), "must be a J1939 address 0..253");
  if (ecu_address > 0xFD) failInput("~ecu_address", std::to_string(ecu_address), "must be a J1939 address 0..253");
  requirePositive("~pose_timeout", pose_timeout);
  requirePositive("~robot_speed_limit", robot_speed_limit);
  speed_source.validate("~speed_source");
}

namespace {
NavigatorOptions validated(const NavigatorOptions& o) {
  o.validate();
  return o;
}
}  // namespace

Navigator::Navigator(const NavigatorOptions& options, const TractorRoute& route, const VehicleParams& vehicle,
                     const TrackerParams& tracker, can::CanDriver& bus)
    : options_(validated(options)),
      route_(route),
      follower_(route, vehicle, tracker),
      passes_(routePassTable(route)),
      max_speed_(std::min(vehicle.robot_max_speed, options.robot_speed_limit)),
      bus_(bus),
      decoder_([&] {
        can::DecoderOptions d;
        d.own_address = options.own_address;
        d.accepted_sources = {options.ecu_address};
        d.any_source_pgns = {can::StopAllImplementOperations::kPgn};  // a stop switch anywhere on the bus
        return d;
      }()),
      speed_source_(options.speed_source) {
  updateState();
}

void Navigator::onPose(const Pose2& estimate, double stamp) {
  requireFinite("pose.x", estimate.x);
  requireFinite("pose.y", estimate.y);
  requireFinite("pose.yaw", estimate.yaw);
  estimate_ = estimate;
  pose_stamp_ = stamp;
  have_pose_ = true;
}

void Navigator::onCooperation(const CooperationCommand& c) {
  last_command_ = c;
  coop_stop_ = c.stop;
  coop_reason_ = c.stop ? c.wait_reason : "";
  follower_.setSpeedLimit(c.speed_limit);
  follower_.setSpeedSetpoint(c.speed_setpoint ? *c.speed_setpoint : std::numeric_limits<double>::quiet_NaN());
  if (c.skip_turn_step && follower_.turnState() == 7) follower_.skipTurnStep();
}

void Navigator::setLocalHold(const std::string& reason) { local_hold_ = reason; }

void Navigator::emergencyStop(const std::string& source, const std::string& reason, double now) {
  estop_.engage(source, reason, now);
}

bool Navigator::resumeEmergencyStop(const std::string& source, std::string* why) {
  return estop_.resume(source, why);
}

void Navigator::readBus() {
  can_frame frame;
  while (bus_.receive(frame, std::chrono::milliseconds(0))) {
    const can::DecodeResult r = decoder_.decode(frame);
    if (!r.ok()) continue;  // counted by the decoder, never applied
    const std::uint32_t pgn = can::pgnOf(r.frame->message);
    ++rx_pgn_[pgn];
    if (const auto* e = std::get_if<can::StopAllImplementOperations>(&r.frame->message)) {
      // Not applied to anything but the latch: a stop switch anywhere stops this tractor.
      if (e->state != can::ImplementOperations::kNotAvailable) estop_.busStopSwitch(r.frame->id.source, e->stops(), now_);
      continue;
    }
    if (r.frame->id.source == options_.ecu_address) last_ecu_frame_ = now_;
    if (const auto* m = std::get_if<can::MachineSelectedSpeed>(&r.frame->message)) {
      speed_source_.offer(SpeedSource::kMachineSelected, *m, now_);
    } else if (const auto* gb = std::get_if<can::GroundBasedSpeedDistance>(&r.frame->message)) {
      speed_source_.offer(SpeedSource::kGroundBased, *gb, now_);
    } else if (const auto* w = std::get_if<can::WheelBasedSpeedDistance>(&r.frame->message)) {
      speed_source_.offer(SpeedSource::kWheelBased, *w, now_);
    } else if (const auto* g = std::get_if<can::GuidanceMachineInfo>(&r.frame->message)) {
      ecu_curvature_ = g->estimated_curvature;  // what the vehicle steers, dead time behind the command
    }
  }
  speed_source_.update(now_);
}

void Navigator::send(const can::IsoMessage& m) {
  can::Addressing a;
  a.source = options_.own_address;
  // PDU1 PGNs (PF < 240) are addressed to the ECU, PDU2 ones are broadcast by definition.
  const std::uint32_t pf = (can::pgnOf(m) >> 8) & 0xFF;
  a.destination = pf < 240 ? options_.ecu_address : can::kGlobalAddress;
  bus_.send(can::encodeFrame(m, a));
  ++tx_pgn_[can::pgnOf(m)];
}

void Navigator::tick(double now) {
  now_ = now;
  readBus();
  const double dt = ticked_ ? std::max(0.0, now - last_tick_) : 0.0;
  last_tick_ = now;
  ticked_ = true;

  std::string hold;
  if (estop_.engaged()) {
    hold = estop_.holdText();
  } else if (!have_pose_) {
    hold = "no pose estimate";
  } else if (now - pose_stamp_ > options_.pose_timeout) {
    hold = "pose estimate stale";
  } else if (!local_hold_.empty()) {
    hold = local_hold_;
  } else if (coop_stop_) {
    hold = coop_reason_.empty() ? "cooperation stop" : coop_reason_;
  }

  can::GuidanceSystemCommand steer;
  can::MachineSelectedSpeedCommand speed;
  speed.speed_limit = options_.robot_speed_limit;
  if (!have_pose_) {
    // Nothing to steer by: ask for standstill, not intending to steer.
    steer.curvature = 0.0;
    steer.status = can::CurvatureCommandStatus::kNotIntendedToSteer;
    speed.speed_setpoint = 0.0;
    speed.direction = can::MachineDirection::kForward;
  } else {
    if (hold.empty()) {
      follower_.resume();
    } else {
      follower_.stop();
    }
    const FollowerCommand cmd = follower_.update(estimate_, dt);
    steer.curvature = std::clamp(cmd.curvature, -8.0, 8.0);
    steer.status = can::CurvatureCommandStatus::kIntendedToSteer;
    speed.speed_setpoint = std::min(std::fabs(cmd.speed), options_.robot_speed_limit);
    const bool reverse = cmd.speed < 0.0 || (cmd.speed == 0.0 && follower_.direction() == Direction::Reverse);
    speed.direction = reverse ? can::MachineDirection::kReverse : can::MachineDirection::kForward;
  }
  send(steer);
  send(speed);
  // Every cycle (ISO 11783-7 asks for 1 s; 100 ms makes the ECU stop within one cycle): the ECU
  // brakes at once on "stop" and only the navigator's "permit" releases it.
  can::StopAllImplementOperations stop_switch;
  const bool stop = estop_.engaged();
  if (stop && !sent_stop_) ++stop_transitions_;
  sent_stop_ = stop;
  stop_switch.transition_count = stop_transitions_;
  stop_switch.state = stop ? can::ImplementOperations::kStop : can::ImplementOperations::kPermit;
  send(stop_switch);
  state_.status = hold;
  updateState();
}

void Navigator::observe(double now) {
  now_ = now;
  readBus();
  updateState();
}

void Navigator::updateState() {
  state_.pose = estimate_;
  state_.speed = speed_source_.speed();
  state_.curvature = follower_.lastCommand().curvature;
  state_.segment_index = static_cast<int>(follower_.segmentIndex());
  state_.vehicle_segment_index = static_cast<int>(follower_.vehicleSegmentIndex());
  // The batch simulator's way (control/FollowerObservation.hpp): vehicle view plus prediction fields.
  FollowerObservationInput in;
  in.estimate = estimate_;
  in.speed = speed_source_.speed();
  in.curvature = ecu_curvature_ ? *ecu_curvature_ : follower_.lastCommand().curvature;
  in.command = &last_command_;
  in.max_speed = max_speed_;
  state_.observation = observeFollower(follower_, route_, passes_, in);
  state_.swath = route_.segments[follower_.segmentIndex()].swath;
  state_.turn_state = follower_.turnState();
  state_.d1 = follower_.distanceToPassEnd();
  state_.lateral_error = follower_.lateralError();
  state_.stopped = !state_.status.empty();
  state_.route_done = follower_.done();
}

}  // namespace tractor_coop_nav
