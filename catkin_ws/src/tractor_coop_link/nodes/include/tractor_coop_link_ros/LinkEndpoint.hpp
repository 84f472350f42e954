#pragma once

#include <ros/ros.h>

#include <atomic>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>

#include "tractor_coop_link/UdpmTransport.hpp"
#include "tractor_coop_link/LinkConfig.hpp"
#include "tractor_coop_link/SecureLink.hpp"

namespace tractor_coop_link_ros {

/// What a link node needs to open its end of the link, read from its private parameters.
struct LinkEndpointOptions {
  tractor_coop::LinkConfig config;
  double diagnostics_period = 1.0;  ///< s (wall), DiagnosticArray period; also sent on every state change
  double poll_timeout = 0.01;       ///< s, longest the link thread blocks in the transport before ticking
};

/// Reads ~link_config (a YAML file whose `link:` map is config/link.yaml's layout; optional), then
/// lets ~self_id, ~peer_id, ~lcm_url, ~key_file, ~channel_prefix, ~watchdog_timeout_s and
/// ~resume_after_s override it, and validates the result (readLinkConfig). `default_self` /
/// `default_peer` apply when neither the file nor a parameter names them.
LinkEndpointOptions readLinkEndpointOptions(const ros::NodeHandle& pnh, const std::string& default_self,
                                            const std::string& default_peer);

/// One end of the authenticated link inside a ROS node: owns the udpm transport (our own receive
/// path on LCM's wire format, never liblcm's), the SecureLink and
/// the thread that polls it; publishes `diagnostics` (DiagnosticArray: rate, latency, drops by
/// reason) and `link_state` (std_msgs/String, latched: waiting | healthy | lost | recovering), and
/// logs the link's events through rosconsole. Callbacks run on the link thread.
class LinkEndpoint {
 public:
  using StopCallback = std::function<void(bool stop_required, const std::string& state)>;

  /// Opens the key file and the LCM URL (InvalidInput naming them on failure). Nothing is sent
  /// before start().
  LinkEndpoint(const LinkEndpointOptions& options, ros::NodeHandle& nh);
  ~LinkEndpoint();
  LinkEndpoint(const LinkEndpoint&) = delete;
  LinkEndpoint& operator=(const LinkEndpoint&) = delete;

  /// Set before start(): accepted peer state / command, and every change of stopRequired().
  void onState(tractor_coop::SecureLink::StateCallback cb) { link_->onState(std::move(cb)); }
  void onCommand(tractor_coop::SecureLink::CommandCallback cb) { link_->onCommand(std::move(cb)); }
  void onStopChange(StopCallback cb) { on_stop_change_ = std::move(cb); }
  /// Called after every poll of the link thread (about every poll_timeout or per packet).
  void onPoll(std::function<void()> cb) { on_poll_ = std::move(cb); }

  /// Starts the link thread (heartbeat, watchdog, receiving).
  void start();
  /// Stops and joins the link thread (also done by the destructor).
  void stop();

  /// Send through the link; a transport failure (e.g. the network is unreachable while the radio
  /// interface is down) is logged (throttled) and counted, never thrown: the watchdog handles the
  /// outage. Returns false if the packet was not sent.
  bool sendState(const tractor_coop_lcm::tractor_state_t& state);
  bool sendCommand(const tractor_coop_lcm::coop_command_t& command);
  /// Packets (any kind, heartbeats included) the transport failed to send.
  std::uint64_t sendFailures() const { return send_failures_.load(); }

  tractor_coop::SecureLink& link() { return *link_; }
  bool stopRequired() const { return link_->stopRequired(); }
  const LinkEndpointOptions& options() const { return options_; }
  /// Publishes the diagnostics now.
  void publishDiagnostics();

 private:
  void run();

  LinkEndpointOptions options_;
  tractor_coop::SteadyClock clock_;
  std::unique_ptr<tractor_coop::PairingKey> key_;
  std::unique_ptr<tractor_coop::UdpmTransport> transport_;
  std::unique_ptr<tractor_coop::SecureLink> link_;
  ros::Publisher diag_pub_;
  ros::Publisher state_pub_;
  ros::WallTimer diag_timer_;
  StopCallback on_stop_change_;
  std::function<void()> on_poll_;
  std::thread thread_;
  std::atomic<bool> running_{false};
  std::atomic<std::uint64_t> send_failures_{0};
  std::mutex diag_mutex_;
};

}  // namespace tractor_coop_link_ros
