#include "tractor_coop_link_ros/LinkEndpoint.hpp"

#include <diagnostic_msgs/DiagnosticArray.h>
#include <std_msgs/String.h>
#include <yaml-cpp/yaml.h>

#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_core/common/YamlRead.hpp"
#include "tractor_coop_link_ros/Conversions.hpp"
#include "tractor_coop_ros/Params.hpp"

namespace tractor_coop_link_ros {

using tractor_coop_ros::optionalParam;

LinkEndpointOptions readLinkEndpointOptions(const ros::NodeHandle& pnh, const std::string& default_self,
                                            const std::string& default_peer) {
  YAML::Node link(YAML::NodeType::Map);
  const std::string file = optionalParam<std::string>(pnh, "link_config", "");
  std::string path = pnh.resolveName("link");
  if (!file.empty()) {
    const tractor_coop::YamlReader root = tractor_coop::YamlReader::fromFile(file);
    link = YAML::Clone(root.child("link").node());
    path = file + ": link";
  }
  if (!link["self_id"]) link["self_id"] = default_self;
  if (!link["peer_id"]) link["peer_id"] = default_peer;
  for (const char* key : {"self_id", "peer_id", "lcm_url", "key_file", "channel_prefix"}) {
    if (pnh.hasParam(key)) link[key] = tractor_coop_ros::requireParam<std::string>(pnh, key);
  }
  if (pnh.hasParam("watchdog_timeout_s"))
    link["watchdog"]["timeout_s"] = tractor_coop_ros::requireParam<double>(pnh, "watchdog_timeout_s");
  if (pnh.hasParam("resume_after_s"))
    link["watchdog"]["resume_after_s"] = tractor_coop_ros::requireParam<double>(pnh, "resume_after_s");
  if (!link["key_file"]) tractor_coop::failInput(pnh.resolveName("key_file"), "<unset>", "must name the pairing key file (or ~link_config)");

  LinkEndpointOptions o;
  o.config = tractor_coop::readLinkConfig(tractor_coop::YamlReader(link, path));
  o.diagnostics_period = optionalParam<double>(pnh, "diagnostics_period", o.diagnostics_period);
  tractor_coop::requireInRange(pnh.resolveName("diagnostics_period"), o.diagnostics_period, 0.05, 60.0);
  return o;
}

LinkEndpoint::LinkEndpoint(const LinkEndpointOptions& options, ros::NodeHandle& nh) : options_(options) {
  key_ = std::make_unique<tractor_coop::PairingKey>(tractor_coop::PairingKey::fromFile(options_.config.key_file));
  transport_ = std::make_unique<tractor_coop::UdpmTransport>(options_.config.lcm_url,
                                                             options_.config.options.max_packet_bytes);
  link_ = std::make_unique<tractor_coop::SecureLink>(options_.config.options, *key_, *transport_, clock_);
  link_->setLogger([](tractor_coop::LinkLogLevel level, const std::string& line) {
    switch (level) {
      case tractor_coop::LinkLogLevel::Info: ROS_INFO_STREAM("link: " << line); break;
      case tractor_coop::LinkLogLevel::Warn: ROS_WARN_STREAM("link: " << line); break;
      case tractor_coop::LinkLogLevel::Error: ROS_ERROR_STREAM("link: " << line); break;
    }
  });
  diag_pub_ = nh.advertise<diagnostic_msgs::DiagnosticArray>("diagnostics", 10);
  state_pub_ = nh.advertise<std_msgs::String>("link_state", 10, true);
  diag_timer_ = nh.createWallTimer(ros::WallDuration(options_.diagnostics_period),
                                   [this](const ros::WallTimerEvent&) { publishDiagnostics(); });
}

LinkEndpoint::~LinkEndpoint() { stop(); }

void LinkEndpoint::start() {
  if (running_.exchange(true)) return;
  thread_ = std::thread([this] { run(); });
}

void LinkEndpoint::stop() {
  running_ = false;
  if (thread_.joinable()) thread_.join();
}

bool LinkEndpoint::sendState(const tractor_coop_lcm::tractor_state_t& state) {
  try {
    link_->sendState(state);
    return true;
  } catch (const std::exception& e) {
    ++send_failures_;
    ROS_WARN_STREAM_THROTTLE(1.0, "link: state not sent: " << e.what());
    return false;
  }
}

bool LinkEndpoint::sendCommand(const tractor_coop_lcm::coop_command_t& command) {
  try {
    link_->sendCommand(command);
    return true;
  } catch (const std::exception& e) {
    ++send_failures_;
    ROS_WARN_STREAM_THROTTLE(1.0, "link: command not sent: " << e.what());
    return false;
  }
}

void LinkEndpoint::publishDiagnostics() {
  std::lock_guard<std::mutex> lock(diag_mutex_);
  diagnostic_msgs::DiagnosticArray a;
  a.header.stamp = ros::Time::now();
  const tractor_coop::LinkStats s = link_->stats();
  a.status.push_back(toDiagnostic(s, ros::this_node::getName() + ": link " + s.self_id + " -> " + s.peer_id));
  diagnostic_msgs::KeyValue kv;
  kv.key = "send_failures";
  kv.value = std::to_string(send_failures_.load());
  a.status.back().values.push_back(kv);
  diag_pub_.publish(a);
}

void LinkEndpoint::run() {
  bool first = true;
  tractor_coop::LinkState last = tractor_coop::LinkState::Waiting;
  while (running_ && ros::ok()) {
    try {
      link_->poll(options_.poll_timeout);
    } catch (const std::exception& e) {
      // A failed heartbeat send throws out of SecureLink::tick() before its watchdog update; the
      // heartbeat is already rescheduled, so a second tick() runs the watchdog without sending.
      ++send_failures_;
      ROS_WARN_STREAM_THROTTLE(1.0, "link: heartbeat not sent: " << e.what());
      try {
        link_->tick();
      } catch (const std::exception& e2) {
        ROS_ERROR_STREAM_THROTTLE(1.0, "link: watchdog tick failed: " << e2.what());
      }
    }
    const tractor_coop::LinkState now = link_->linkState();
    if (first || now != last) {
      const std::string name = tractor_coop::linkStateName(now);
      std_msgs::String m;
      m.data = name;
      state_pub_.publish(m);
      if (!first) ROS_INFO_STREAM("link state " << tractor_coop::linkStateName(last) << " -> " << name);
      if (on_stop_change_) on_stop_change_(now != tractor_coop::LinkState::Healthy, name);
      publishDiagnostics();
      last = now;
      first = false;
    }
    if (on_poll_) on_poll_();
  }
}

}  // namespace tractor_coop_link_ros
