#include "tractor_coop_link/LinkWatchdog.hpp"

#include <cstdio>

#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_link/Clock.hpp"

namespace tractor_coop {
namespace {

std::string seconds(double s) {
  char buf[32];
  std::snprintf(buf, sizeof(buf), "%.2f s", s);
  return buf;
}

}  // namespace

void WatchdogOptions::validate() const {
  requireInRange("watchdog.timeout_s", timeout_s, 0.01, 60.0);
  requireInRange("watchdog.resume_after_s", resume_after_s, 0.0, 600.0);
}

const char* linkStateName(LinkState state) {
  switch (state) {
    case LinkState::Waiting:
      return "waiting";
    case LinkState::Healthy:
      return "healthy";
    case LinkState::Lost:
      return "lost";
    case LinkState::Recovering:
      return "recovering";
  }
  return "unknown";
}

LinkWatchdog::LinkWatchdog(WatchdogOptions options, std::string peer_id)
    : options_(options), peer_id_(std::move(peer_id)) {
  options_.validate();
  timeout_ns_ = secondsToNs(options_.timeout_s);
  resume_ns_ = secondsToNs(options_.resume_after_s);
}

bool LinkWatchdog::good(std::int64_t now_ns) const {
  return have_heartbeat_ && now_ns - last_heartbeat_ns_ <= timeout_ns_ && peer_hears_us_;
}

double LinkWatchdog::silenceSeconds(std::int64_t now_ns) const {
  return have_heartbeat_ ? (now_ns - last_heartbeat_ns_) * 1e-9 : -1.0;
}

std::vector<LinkEvent> LinkWatchdog::heartbeat(std::int64_t now_ns, bool peer_hears_us,
                                               std::int32_t peer_lost_count) {
  std::vector<LinkEvent> events;
  // A heartbeat after a long gap: the gap itself was a loss, even if nobody called update().
  evaluate(now_ns, events);
  const bool peer_saw_loss = have_peer_lost_count_ && peer_lost_count > peer_lost_count_;
  have_peer_lost_count_ = true;
  peer_lost_count_ = peer_lost_count;  // a restarted peer counts from 0 again: no event
  if (peer_saw_loss && state_ == LinkState::Healthy) {
    state_ = LinkState::Lost;
    lost_at_ns_ = now_ns;
    events.push_back({LinkEvent::Kind::Lost, now_ns,
                      "link lost: " + peer_id_ + " reported a link loss; commanding stop"});
  } else if (peer_saw_loss && state_ == LinkState::Recovering) {
    state_ = ever_healthy_ ? LinkState::Lost : LinkState::Waiting;  // recovery starts over
  }
  have_heartbeat_ = true;
  last_heartbeat_ns_ = now_ns;
  peer_hears_us_ = peer_hears_us;
  evaluate(now_ns, events);
  return events;
}

std::vector<LinkEvent> LinkWatchdog::update(std::int64_t now_ns) {
  std::vector<LinkEvent> events;
  evaluate(now_ns, events);
  return events;
}

void LinkWatchdog::evaluate(std::int64_t now_ns, std::vector<LinkEvent>& events) {
  const bool ok = good(now_ns);
  switch (state_) {
    case LinkState::Healthy:
      if (!ok) {
        state_ = LinkState::Lost;
        lost_at_ns_ = now_ns;
        std::string why;
        if (have_heartbeat_ && now_ns - last_heartbeat_ns_ > timeout_ns_) {
          why = "no heartbeat from " + peer_id_ + " for " + seconds(silenceSeconds(now_ns));
        } else {
          why = peer_id_ + " reports it does not hear us";
        }
        events.push_back({LinkEvent::Kind::Lost, now_ns,
                          "link lost: " + why + " (timeout " + seconds(options_.timeout_s) +
                              "); commanding stop"});
      }
      break;
    case LinkState::Waiting:
    case LinkState::Lost:
      if (ok) {
        state_ = LinkState::Recovering;
        healthy_since_ns_ = now_ns;
      }
      break;
    case LinkState::Recovering:
      if (!ok) {
        state_ = ever_healthy_ ? LinkState::Lost : LinkState::Waiting;
      }
      break;
  }
  if (state_ == LinkState::Recovering && now_ns - healthy_since_ns_ >= resume_ns_) {
    state_ = LinkState::Healthy;
    if (ever_healthy_) {
      events.push_back({LinkEvent::Kind::Resumed, now_ns,
                        "link resumed: healthy for " + seconds((now_ns - healthy_since_ns_) * 1e-9) +
                            " after " + seconds((now_ns - lost_at_ns_) * 1e-9) +
                            " lost; work may resume"});
    } else {
      events.push_back({LinkEvent::Kind::Established, now_ns,
                        "link established with " + peer_id_ + ": healthy for " +
                            seconds((now_ns - healthy_since_ns_) * 1e-9)});
    }
    ever_healthy_ = true;
  }
}

}  // namespace tractor_coop
