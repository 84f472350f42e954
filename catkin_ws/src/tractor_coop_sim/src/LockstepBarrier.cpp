#include "tractor_coop_sim/LockstepBarrier.hpp"

#include <set>

#include "tractor_coop_core/common/Validate.hpp"

namespace tractor_coop_sim {

void LockstepBarrier::Options::validate() const {
  tractor_coop::requirePositive("silence_timeout", silence_timeout);
  tractor_coop::requirePositive("startup_timeout", startup_timeout);
  std::set<std::string> unique;
  for (const auto& p : participants) {
    if (p.empty()) tractor_coop::failInput("participants", "\"\"", "names must not be empty");
    if (!unique.insert(p).second) tractor_coop::failInput("participants", p, "is listed twice");
  }
}

LockstepBarrier::LockstepBarrier(Options options, double wall_start)
    : options_(std::move(options)), wall_start_(wall_start) {
  options_.validate();
  for (const auto& p : options_.participants) participants_[p] = Participant{};
}

bool LockstepBarrier::ack(const std::string& node, double stamp, double period, double wall_now) {
  auto it = participants_.find(node);
  if (it == participants_.end()) return false;
  Participant& p = it->second;
  p.seen = true;
  p.dropped = false;
  p.stamp = stamp;
  p.period = period > 0.0 ? period : 0.0;
  p.wall_last = wall_now;
  return true;
}

LockstepBarrier::State LockstepBarrier::check(double current, double wall_now) {
  constexpr double kEps = 1e-9;
  bool all_ready = true;
  for (auto& kv : participants_) {
    Participant& p = kv.second;
    if (!p.seen) {
      if (wall_now - wall_start_ > options_.startup_timeout) return State::StartupTimedOut;
      all_ready = false;
      continue;
    }
    if (p.dropped) continue;
    // Ready if nothing of this participant is due at or before `current`.
    const bool ready = p.stamp + p.period > current + kEps || p.stamp >= current - kEps;
    if (ready) continue;
    if (wall_now - p.wall_last > options_.silence_timeout) {
      p.dropped = true;
      continue;
    }
    all_ready = false;
  }
  return all_ready ? State::MayAdvance : State::Waiting;
}

std::vector<std::string> LockstepBarrier::dropped() const {
  std::vector<std::string> out;
  for (const auto& kv : participants_)
    if (kv.second.dropped) out.push_back(kv.first);
  return out;
}

std::vector<std::string> LockstepBarrier::neverSeen() const {
  std::vector<std::string> out;
  for (const auto& kv : participants_)
    if (!kv.second.seen) out.push_back(kv.first);
  return out;
}

}  // namespace tractor_coop_sim
