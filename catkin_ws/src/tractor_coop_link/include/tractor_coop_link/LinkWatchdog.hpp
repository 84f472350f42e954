#pragma once

#include <cstdint>
#include <string>
#include <vector>

namespace tractor_coop {

/// Watchdog limits; validate() throws InvalidInput naming the field.
struct WatchdogOptions {
  double timeout_s = 0.5;       ///< silence (no accepted heartbeat) after which the link is lost
  double resume_after_s = 1.0;  ///< the link must be healthy this long before work resumes
  void validate() const;
};

/// Link state as the tractor sees it. Only Healthy lets the tractor work.
enum class LinkState { Waiting, Healthy, Lost, Recovering };

/// "waiting", "healthy", "lost", "recovering".
const char* linkStateName(LinkState state);

/// A change the nodes act on (stop / resume) and log.
struct LinkEvent {
  enum class Kind { Established, Lost, Resumed };
  Kind kind;
  std::int64_t at_ns;
  std::string message;  ///< one line for the log: "link lost: no heartbeat from rt2 for 0.52 s"
};

/// Decides from accepted heartbeats whether the link is healthy. Healthy means: the last
/// heartbeat from the peer is at most timeout_s old and says the peer hears us too (so a link
/// that works one way only stops both tractors). Work (re)starts only after resume_after_s of
/// unbroken health. Time is passed in, so tests drive it.
class LinkWatchdog {
 public:
  explicit LinkWatchdog(WatchdogOptions options, std::string peer_id = "peer");

  /// An accepted heartbeat arrived at `now_ns`. `peer_hears_us`: the peer has heard us within the
  /// timeout. `peer_lost_count`: how often the peer declared the link lost; if it went up, the
  /// peer saw a loss we may have missed (an outage right at the timeout), so we stop as well.
  std::vector<LinkEvent> heartbeat(std::int64_t now_ns, bool peer_hears_us,
                                   std::int32_t peer_lost_count = 0);
  /// Re-evaluates at `now_ns` (call often, e.g. every heartbeat period or faster).
  std::vector<LinkEvent> update(std::int64_t now_ns);

  LinkState state() const { return state_; }
  /// True unless Healthy: the tractor must stand still.
  bool stopRequired() const { return state_ != LinkState::Healthy; }
  /// Seconds since the last accepted heartbeat, -1 if none yet.
  double silenceSeconds(std::int64_t now_ns) const;
  const WatchdogOptions& options() const { return options_; }

 private:
  bool good(std::int64_t now_ns) const;
  void evaluate(std::int64_t now_ns, std::vector<LinkEvent>& events);

  WatchdogOptions options_;
  std::string peer_id_;
  std::int64_t timeout_ns_;
  std::int64_t resume_ns_;
  LinkState state_ = LinkState::Waiting;
  bool have_heartbeat_ = false;
  std::int64_t last_heartbeat_ns_ = 0;
  bool peer_hears_us_ = false;
  std::int64_t healthy_since_ns_ = 0;  // start of the current unbroken healthy stretch
  std::int64_t lost_at_ns_ = 0;
  bool ever_healthy_ = false;
  bool have_peer_lost_count_ = false;
  std::int32_t peer_lost_count_ = 0;
};

}  // namespace tractor_coop
