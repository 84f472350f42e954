#include "tractor_coop_can/EcuStub.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "tractor_coop_core/common/Validate.hpp"

namespace tractor_coop {
namespace can {

void EcuStubOptions::validate(const std::string& name) const {
  requirePositive(name + ".command_timeout", command_timeout);
  requirePositive(name + ".status_period", status_period);
  for (auto [field, value] : {std::pair<const char*, std::uint8_t>{"ecu_address", ecu_address},
                              std::pair<const char*, std::uint8_t>{"navigator_address", navigator_address}}) {
    if (value >= 0xFE) failInput(name + "." + field, std::to_string(value), "0xFE and 0xFF are not node addresses");
  }
  if (ecu_address == navigator_address) {
    failInput(name + ".navigator_address", std::to_string(navigator_address), "must differ from ecu_address");
  }
  if (!send_machine_selected_speed && !send_ground_based_speed && !send_wheel_based_speed) {
    failInput(name + ".send_wheel_based_speed", "false",
              "at least one speed report (machine selected, ground-based, wheel-based) must be sent: the navigator's "
              "speed comes from them");
  }
}

namespace {
DecoderOptions decoderOptions(const EcuStubOptions& o) {
  o.validate("ecu_stub");
  DecoderOptions d;
  d.own_address = o.ecu_address;
  d.accepted_sources = {o.navigator_address};
  d.any_source_pgns = {StopAllImplementOperations::kPgn};  // any stop switch on the bus counts
  return d;
}
}  // namespace

EcuStub::EcuStub(CanDriver& bus, VehiclePlant& plant, EcuStubOptions options)
    : bus_(bus), plant_(plant), options_(options), decoder_(decoderOptions(options)) {}

void EcuStub::applyStopSwitch(const StopAllImplementOperations& m, std::uint8_t source) {
  auto it = stop_switches_.find(source);
  // A transition count that moved without a stop seen from that source: a stop frame was missed.
  const bool missed = it != stop_switches_.end() && m.transition_count != it->second.transitions && !m.stops();
  StopSwitch& sw = stop_switches_[source];
  sw.stop = m.stops() || missed || (m.state == ImplementOperations::kNotAvailable && sw.stop);
  sw.transitions = m.transition_count;
  if (sw.stop) {
    if (!estop_) estop_source_ = source;
    estop_ = true;
    return;
  }
  // Released only by the navigator's explicit permit (the operator's resume), never by silence,
  // and only once no stop switch on the bus is still pressed.
  if (estop_ && source == options_.navigator_address && m.state == ImplementOperations::kPermit) {
    const bool any = std::any_of(stop_switches_.begin(), stop_switches_.end(), [](const auto& kv) { return kv.second.stop; });
    if (!any) estop_ = false;
  }
}

void EcuStub::apply(const IsoMessage& message, std::uint8_t source, double now) {
  if (const auto* e = std::get_if<StopAllImplementOperations>(&message)) {
    applyStopSwitch(*e, source);
    return;
  }
  if (source != options_.navigator_address) return;  // only the stop switch is taken from others
  if (const auto* g = std::get_if<GuidanceSystemCommand>(&message)) {
    // Not intended to steer: the navigator has let go; the stub holds the wheels straight.
    curvature_cmd_ = g->status == CurvatureCommandStatus::kIntendedToSteer ? g->curvature : 0.0;
    last_guidance_ = now;
  } else if (const auto* s = std::get_if<MachineSelectedSpeedCommand>(&message)) {
    const double magnitude = std::min({s->speed_setpoint, s->speed_limit, plant_.params().max_speed});
    speed_limited_ = std::min(s->speed_setpoint, s->speed_limit) > plant_.params().max_speed;
    if (s->direction == MachineDirection::kForward) {
      speed_cmd_ = magnitude;
    } else if (s->direction == MachineDirection::kReverse) {
      speed_cmd_ = -magnitude;
    } else {
      speed_cmd_ = 0.0;  // direction error / not available: do not move
    }
    last_speed_ = now;
  } else if (const auto* f = std::get_if<TractorFunctionCommand>(&message)) {
    // "No change" fields keep the current state.
    if (f->shuttle != ShuttleDirection::kNoChange) functions_.shuttle = f->shuttle;
    if (f->pto != BitState::kNotAvailable) functions_.pto = f->pto;
    if (f->engine_stop != BitState::kNotAvailable) functions_.engine_stop = f->engine_stop;
    if (f->brake != BitState::kNotAvailable) functions_.brake = f->brake;
    if (f->hitch_position_percent) functions_.hitch_position_percent = f->hitch_position_percent;
    if (f->gear) functions_.gear = f->gear;
    if (f->engine_speed_rpm) functions_.engine_speed_rpm = f->engine_speed_rpm;
  }
  // Status messages of other nodes are not commands for the ECU.
}

void EcuStub::step(double dt) {
  requirePositive("EcuStub.step dt", dt);
  const double now = plant_.time();
  can_frame frame{};
  while (bus_.receive(frame, std::chrono::milliseconds(0))) {
    if (tap_) tap_(frame);
    const DecodeResult r = decoder_.decode(frame);
    if (r.ok()) apply(r.frame->message, r.frame->id.source, now);
  }
  // Lost once a full command_timeout has passed without a valid command (1 ns slack for rounding),
  // so the stop starts within the timeout, not one cycle after it.
  const auto stale = [&](double last) { return last < 0.0 || now - last >= options_.command_timeout - 1e-9; };
  lost_ = stale(last_guidance_) || stale(last_speed_);
  const bool brake = functions_.brake == BitState::kOn;
  const bool engine_stopped = functions_.engine_stop == BitState::kOn;
  holding_ = estop_ || lost_ || brake || engine_stopped;
  if (holding_) {
    plant_.emergencyStop();
  } else if (plant_.emergencyStopped()) {
    plant_.clearEmergencyStop();
  }
  const bool neutral = functions_.shuttle == ShuttleDirection::kNeutral;
  plant_.command(curvature_cmd_, holding_ || neutral ? 0.0 : speed_cmd_);
  plant_.step(dt);
  if (plant_.speed() < 0.0) reverse_ = true;
  if (plant_.speed() > 0.0) reverse_ = false;
  // 1 ns slack: the plant clock is a sum of steps, and a status that slipped a cycle late would give
  // the navigator a speed one cycle old now and then.
  if (plant_.time() >= next_status_ - 1e-9) {
    sendStatus();
    // Keep the 100 ms grid; after a long step send once, not a burst.
    while (next_status_ <= plant_.time() + 1e-9) next_status_ += options_.status_period;
  }
}

std::string EcuStub::holdReason() const {
  if (estop_) return "emergency stop";
  if (lost_) return "commands lost";
  if (functions_.brake == BitState::kOn) return "brake on";
  if (functions_.engine_stop == BitState::kOn) return "engine stopped";
  return "";
}

void EcuStub::send(const IsoMessage& message) {
  // Machine Info (PDU1) goes to the navigator; the PDU2 messages are broadcasts.
  const std::uint8_t destination = isPdu1(pgnOf(message)) ? options_.navigator_address : kGlobalAddress;
  const can_frame f = encodeFrame(message, Addressing{options_.ecu_address, destination, {}});
  bus_.send(f);
  if (tap_) tap_(f);
}

void EcuStub::sendStatus() {
  GuidanceMachineInfo info;
  // The codec range is +-8.03 1/m; a plant never realises more, clamp only guards the encoder.
  info.estimated_curvature = std::clamp(plant_.curvature(), -8.0, 8.0);
  info.mechanical_system_lockout = BitState::kOff;
  info.steering_readiness = holding_ ? BitState::kOff : BitState::kOn;
  info.steering_input_position = BitState::kOff;
  info.request_reset_command_status = BitState::kOff;
  const double max_k = plant_.params().maxPlantCurvature();
  // ISO sign: + = right. A left command beyond the limit means only "higher" (more right) values act.
  if (curvature_cmd_ > max_k) {
    info.limit_status = LimitStatus::kLimitedLow;
  } else if (curvature_cmd_ < -max_k) {
    info.limit_status = LimitStatus::kLimitedHigh;
  } else {
    info.limit_status = LimitStatus::kNotLimited;
  }
  info.exit_reason_code = 0x3F;
  info.remote_engage_switch = BitState::kNotAvailable;
  send(info);

  // The three speed reports carry the same plant speed and odometer at the same resolution; the
  // Machine Selected Speed goes first, right after Machine Info.
  SpeedDistance measured;
  measured.speed = std::min(std::abs(plant_.speed()), kMaxSpeed);
  measured.distance = std::fmod(plant_.odometer(), kMaxDistance);  // J1939 distance wraps
  measured.direction = reverse_ ? MachineDirection::kReverse : MachineDirection::kForward;
  if (options_.send_machine_selected_speed) {
    MachineSelectedSpeed selected;
    static_cast<SpeedDistance&>(selected) = measured;
    selected.source = options_.send_ground_based_speed ? SpeedSource::kGroundBased : SpeedSource::kWheelBased;
    // Exit reason: 5 "remote command timeout" while the commands are lost, 0 "all clear" while
    // driving on them, n/a for the other holds (no ISO code says e-stop, brake or engine stop).
    selected.exit_reason_code = lost_ ? 5 : (holding_ ? 0x3F : 0);
    if (holding_) {
      selected.limit_status = LimitStatus::kOperatorLimited;  // the request cannot be implemented
    } else if (speed_limited_) {
      selected.limit_status = LimitStatus::kLimitedHigh;
    } else {
      selected.limit_status = LimitStatus::kNotLimited;
    }
    send(selected);
  }
  if (options_.send_wheel_based_speed) {
    WheelBasedSpeedDistance wheel;
    static_cast<SpeedDistance&>(wheel) = measured;
    wheel.key_switch = functions_.engine_stop == BitState::kOn ? BitState::kOff : BitState::kOn;
    wheel.implement_start_stop = BitState::kNotAvailable;
    wheel.operator_direction_reversed = BitState::kOff;
    send(wheel);
  }
  if (options_.send_ground_based_speed) {
    GroundBasedSpeedDistance ground;
    static_cast<SpeedDistance&>(ground) = measured;
    send(ground);
  }

  TractorFunctionStatus status;
  static_cast<TractorFunctions&>(status) = functions_;
  if (status.shuttle == ShuttleDirection::kNoChange) {
    status.shuttle = reverse_ ? ShuttleDirection::kReverse : ShuttleDirection::kForward;
  }
  if (holding_) status.brake = BitState::kOn;  // the ECU stop brakes
  send(status);
  ++status_cycles_;
}

}  // namespace can
}  // namespace tractor_coop
