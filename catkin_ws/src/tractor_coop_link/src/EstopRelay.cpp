#include "tractor_coop_link/EstopRelay.hpp"

#include "tractor_coop_core/common/Validate.hpp"

namespace tractor_coop {

EstopRelay::EstopRelay(double resume_window_s) : window_(resume_window_s) {
  requirePositive("estop relay resume_window_s", resume_window_s);
}

void EstopRelay::local(bool engaged, std::uint32_t resumes, double now_s) {
  // The first report only sets the baseline: resumes before this relay started are old news.
  if (have_resumes_ && resumes != resumes_) resume_until_ = now_s + window_;
  resumes_ = resumes;
  have_resumes_ = true;
  engaged_ = engaged;
}

EstopSignal EstopRelay::outgoing(double now_s) const {
  EstopSignal s;
  s.engaged = engaged_;
  s.resume = !engaged_ && now_s <= resume_until_;
  return s;
}

EstopAction EstopRelay::incoming(const EstopSignal& peer) {
  const EstopSignal last = peer_;
  peer_ = peer;
  if (peer.engaged && !last.engaged) return engaged_ ? EstopAction::None : EstopAction::Engage;
  if (peer.resume && !last.resume) return engaged_ ? EstopAction::Resume : EstopAction::None;
  return EstopAction::None;
}

void EstopRelay::peerLost() { peer_ = EstopSignal{}; }

}  // namespace tractor_coop
