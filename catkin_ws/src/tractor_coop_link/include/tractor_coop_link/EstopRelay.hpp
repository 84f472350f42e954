#pragma once

#include <cstdint>

namespace tractor_coop {

/// The emergency stop as it crosses the link: the sender's latch level and a resume mark that the
/// sender repeats for a while after each explicit resume (packets may be lost; the link is
/// authenticated and replay-protected, so a mark cannot be forged or replayed).
struct EstopSignal {
  bool engaged = false;  ///< the sender's tractor is held by its e-stop latch
  bool resume = false;   ///< the sender accepted an explicit resume within the last resume window
};

/// What a received EstopSignal asks this side to do.
enum class EstopAction { None, Engage, Resume };

/// One end's relay of the emergency stop between its local latch (the navigator's, reported on
/// estop_state) and the peer, so an e-stop or a resume on either tractor acts on both (docs/faults.md).
/// Edges, never levels, cause local actions: the peer's engaged going false -> true engages here
/// (the first signal after start or after link loss counts as an edge from "released"), the peer's
/// resume mark going false -> true resumes here. So a local resume is not undone by the peer's
/// still-engaged level while the resume travels, and a new local e-stop is not undone by the peer's
/// repeated resume mark. Link loss never resumes: it only forgets the peer's last signal, so a peer
/// still engaged when the link returns engages this side again (the two agree, in the safe direction).
/// ROS-free; time in s on any monotonic clock.
class EstopRelay {
 public:
  /// `resume_window_s`: how long the resume mark is repeated after a local resume (> 0).
  explicit EstopRelay(double resume_window_s = 1.0);

  /// The local latch as last reported: engaged, and the count of explicit resumes it accepted.
  void local(bool engaged, std::uint32_t resumes, double now_s);
  /// What to send the peer now.
  EstopSignal outgoing(double now_s) const;
  /// A signal received from the peer: the local action it calls for.
  EstopAction incoming(const EstopSignal& peer);
  /// The link is lost: forget the peer's last signal (nothing is resumed).
  void peerLost();

  bool localEngaged() const { return engaged_; }
  bool peerEngaged() const { return peer_.engaged; }

 private:
  double window_;
  bool engaged_ = false;
  bool have_resumes_ = false;
  std::uint32_t resumes_ = 0;
  double resume_until_ = -1.0;
  EstopSignal peer_;
};

}  // namespace tractor_coop
