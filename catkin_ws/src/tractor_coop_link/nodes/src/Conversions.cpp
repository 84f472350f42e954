#include "tractor_coop_link_ros/Conversions.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <sstream>

#include "tractor_coop_link/Envelope.hpp"

namespace tractor_coop_link_ros {

namespace {

using tractor_coop_lcm::coop_command_t;
using tractor_coop_lcm::tractor_state_t;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

template <typename T>
std::string str(const T& v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

// The wire form of the command's speeds, the same in LCM and ROS: NaN means no setpoint, and a
// negative (or NaN) setpoint or limit received counts as none / 0.
double wireSetpoint(const std::optional<double>& v) { return v ? *v : kNaN; }
std::optional<double> setpointFromWire(double v) {
  return std::isfinite(v) && v >= 0.0 ? std::optional<double>(v) : std::nullopt;
}
double limitFromWire(double v) { return v >= 0.0 ? v : 0.0; }  // NaN compares false -> 0

diagnostic_msgs::KeyValue kv(const std::string& key, const std::string& value) {
  diagnostic_msgs::KeyValue k;
  k.key = key;
  k.value = value;
  return k;
}

}  // namespace

coop_command_t toLcm(const tractor_coop::CooperationCommand& c, std::int64_t stamp_ns) {
  coop_command_t m{};
  m.stamp_ns = stamp_ns;
  m.target_speed = wireSetpoint(c.speed_setpoint);
  m.action = c.stop ? +coop_command_t::ACTION_STOP : +coop_command_t::ACTION_RESUME;
  m.skip_turn_state = c.skip_turn_step ? 7 : 0;
  m.speed_limit = c.speed_limit;
  const std::size_t n = std::min(c.wait_reason.size(), sizeof(m.reason) - 1);  // keep a terminating 0
  std::memcpy(m.reason, c.wait_reason.data(), n);
  return m;
}

tractor_coop::CooperationCommand fromLcm(const coop_command_t& m, bool previous_stop) {
  tractor_coop::CooperationCommand c;
  if (m.action == coop_command_t::ACTION_STOP)
    c.stop = true;
  else if (m.action == coop_command_t::ACTION_RESUME)
    c.stop = false;
  else
    c.stop = previous_stop;
  c.speed_setpoint = setpointFromWire(m.target_speed);
  c.speed_limit = limitFromWire(m.speed_limit);
  c.skip_turn_step = m.skip_turn_state == 7;
  const char* r = reinterpret_cast<const char*>(m.reason);
  c.wait_reason.assign(r, strnlen(r, sizeof(m.reason)));
  return c;
}

tractor_coop_msgs::CoopCommand toMessage(const tractor_coop::CooperationCommand& c, const std::string& tractor_id,
                                         const ros::Time& stamp) {
  tractor_coop_msgs::CoopCommand m;
  m.header.stamp = stamp;
  m.tractor_id = tractor_id;
  m.stop = c.stop;
  m.speed_setpoint = wireSetpoint(c.speed_setpoint);
  m.speed_limit = c.speed_limit;
  m.skip_turn_step = c.skip_turn_step;
  m.reason = c.wait_reason;
  return m;
}

tractor_coop::CooperationCommand fromMessage(const tractor_coop_msgs::CoopCommand& m) {
  tractor_coop::CooperationCommand c;
  c.stop = m.stop;
  c.speed_setpoint = setpointFromWire(m.speed_setpoint);
  c.speed_limit = limitFromWire(m.speed_limit);
  c.skip_turn_step = m.skip_turn_step;
  c.wait_reason = m.reason;
  return c;
}

tractor_state_t toLcm(const tractor_coop_msgs::TractorState& msg, bool link_lost) {
  tractor_state_t s{};
  s.stamp_ns = static_cast<std::int64_t>(msg.header.stamp.toNSec());
  s.x = msg.pose.x;
  s.y = msg.pose.y;
  s.yaw = msg.pose.theta;
  s.speed = msg.speed;
  s.pass_index = msg.pass_index;
  s.turn_state = msg.turn_state;
  s.d1 = msg.d1;
  s.d2 = kNaN;
  s.curvature = msg.curvature;
  s.intended_speed = msg.intended_speed;
  s.stop_distance = msg.stop_distance;
  s.rollout_distance = msg.rollout_distance;
  s.rest_distance = msg.rest_distance;
  s.flags = tractor_state_t::FLAG_AUTONOMOUS;
  if (msg.stopped) s.flags |= tractor_state_t::FLAG_STOPPED;
  if (msg.route_done) s.flags |= tractor_state_t::FLAG_ROUTE_DONE;
  if (msg.has_prediction) s.flags |= tractor_state_t::FLAG_PREDICTION;
  if (link_lost) s.flags |= tractor_state_t::FLAG_LINK_LOST;
  return s;
}

tractor_coop_msgs::TractorState fromLcm(const tractor_state_t& s, const std::string& tractor_id,
                                        const std::string& frame_id) {
  tractor_coop_msgs::TractorState m;
  if (s.stamp_ns > 0) m.header.stamp.fromNSec(static_cast<std::uint64_t>(s.stamp_ns));
  m.header.frame_id = frame_id;
  m.tractor_id = tractor_id;
  m.pose.x = s.x;
  m.pose.y = s.y;
  m.pose.theta = s.yaw;
  m.speed = s.speed;
  m.segment_index = -1;
  m.pass_index = s.pass_index;
  m.swath = -1;
  m.turn_state = static_cast<std::uint8_t>(std::clamp(s.turn_state, 0, 255));
  m.d1 = s.d1;
  m.curvature = s.curvature;
  m.has_prediction = (s.flags & tractor_state_t::FLAG_PREDICTION) != 0;
  m.intended_speed = s.intended_speed;
  m.stop_distance = s.stop_distance;
  m.rollout_distance = s.rollout_distance;
  m.rest_distance = s.rest_distance;
  m.stopped = (s.flags & tractor_state_t::FLAG_STOPPED) != 0;
  m.route_done = (s.flags & tractor_state_t::FLAG_ROUTE_DONE) != 0;
  if (s.flags & tractor_state_t::FLAG_LINK_LOST) m.status = kLinkLostReason;
  return m;
}

tractor_coop::TractorObservation toObservation(const tractor_coop_msgs::TractorState& m) {
  tractor_coop::TractorObservation o;
  o.pose = {m.pose.x, m.pose.y, m.pose.theta};
  o.speed = m.speed;
  if (m.has_prediction) {  // otherwise the defaults: unknown (observed speed only, no caps, straight)
    o.curvature = m.curvature;
    o.intended_speed = m.intended_speed;
    o.stop_distance = m.stop_distance;
    o.rollout_distance = m.rollout_distance;
    o.rest_distance = m.rest_distance;
  }
  o.pass_index = m.pass_index;
  o.turn_state = static_cast<tractor_coop::TurnState>(m.turn_state);
  o.route_done = m.route_done;
  o.pass_start = {m.pass_start.x, m.pass_start.y};
  o.pass_end = {m.pass_end.x, m.pass_end.y};
  return o;
}

diagnostic_msgs::DiagnosticStatus toDiagnostic(const tractor_coop::LinkStats& s, const std::string& name) {
  diagnostic_msgs::DiagnosticStatus d;
  d.name = name;
  d.hardware_id = s.self_id + "<->" + s.peer_id;
  if (s.link_state == "healthy") {
    d.level = diagnostic_msgs::DiagnosticStatus::OK;
    d.message = "healthy";
  } else if (s.link_state == "lost") {
    d.level = diagnostic_msgs::DiagnosticStatus::ERROR;
    d.message = "link lost: tractor stopped";
  } else {
    d.level = diagnostic_msgs::DiagnosticStatus::WARN;
    d.message = s.link_state + ": tractor stopped";
  }
  d.values.push_back(kv("link_state", s.link_state));
  d.values.push_back(kv("stop_required", s.stop_required ? "true" : "false"));
  d.values.push_back(kv("link_lost_count", str(s.link_lost_count)));
  d.values.push_back(kv("boot_id", str(s.boot_id)));
  d.values.push_back(kv("peer_boot_id", str(s.peer_boot_id)));
  d.values.push_back(kv("rx_rate_hz", str(s.rx_rate_hz)));
  d.values.push_back(kv("heartbeat_rate_hz", str(s.heartbeat_rate_hz)));
  d.values.push_back(kv("last_heartbeat_age_s", str(s.last_heartbeat_age_s)));
  d.values.push_back(kv("heartbeat_age_max_s", str(s.heartbeat_age_max_s)));
  d.values.push_back(kv("rtt_last_s", str(s.rtt_last_s)));
  d.values.push_back(kv("rtt_mean_s", str(s.rtt_mean_s)));
  d.values.push_back(kv("rtt_max_s", str(s.rtt_max_s)));
  d.values.push_back(kv("rtt_samples", str(s.rtt_samples)));
  d.values.push_back(kv("latency_one_way_est_s", str(0.5 * s.rtt_mean_s)));
  d.values.push_back(kv("sent_state", str(s.sent_state)));
  d.values.push_back(kv("sent_command", str(s.sent_command)));
  d.values.push_back(kv("sent_heartbeat", str(s.sent_heartbeat)));
  d.values.push_back(kv("accepted_state", str(s.accepted_state)));
  d.values.push_back(kv("accepted_command", str(s.accepted_command)));
  d.values.push_back(kv("accepted_heartbeat", str(s.accepted_heartbeat)));
  for (int r = 0; r < tractor_coop::kDropReasonCount; ++r) {
    const auto reason = static_cast<tractor_coop::DropReason>(r);
    d.values.push_back(kv(std::string("dropped_") + tractor_coop::dropReasonName(reason), str(s.dropped[r])));
  }
  d.values.push_back(kv("dropped_total", str(s.droppedTotal())));
  // The receive path in front of the link (UdpmTransport): datagrams refused before any check above.
  d.values.push_back(kv("udpm_received", str(s.datagrams.received)));
  d.values.push_back(kv("udpm_accepted", str(s.datagrams.accepted)));
  d.values.push_back(kv("udpm_own_echo", str(s.datagrams.own_echo)));
  for (int r = 0; r < tractor_coop::kUdpmDropCount; ++r) {
    const auto reason = static_cast<tractor_coop::UdpmDrop>(r);
    d.values.push_back(kv(std::string("udpm_dropped_") + tractor_coop::udpmDropName(reason), str(s.datagrams.dropped[r])));
  }
  d.values.push_back(kv("udpm_dropped_total", str(s.datagrams.droppedTotal())));
  return d;
}

}  // namespace tractor_coop_link_ros
