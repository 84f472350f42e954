#include "tractor_coop_ros/LockstepInputs.hpp"

#include <limits>

#include "tractor_coop_core/common/Validate.hpp"

namespace tractor_coop_ros {

namespace {
constexpr double kNever = -std::numeric_limits<double>::infinity();
}

LockstepInputs::LockstepInputs(double give_up_after) : give_up_after_(give_up_after) {
  tractor_coop::requirePositive("lock-step input give_up_after", give_up_after_);
}

void LockstepInputs::received(const std::string& input, double stamp) {
  Input& in = inputs_.emplace(input, Input{kNever}).first->second;
  if (stamp > in.stamp) in.stamp = stamp;
}

void LockstepInputs::beginWait(double wall_now) { wait_start_ = wall_now; }

bool LockstepInputs::ready(const std::vector<LockstepNeed>& needs, double wall_now, std::vector<std::string>* given_up) {
  bool all = true;
  const bool timed_out = wall_now - wait_start_ >= give_up_after_;
  for (const LockstepNeed& n : needs) {
    Input& in = inputs_.emplace(n.input, Input{kNever}).first->second;
    if (in.given_up) {
      // Awaited again once it has caught up with the cycles: a producer that resumed behind the
      // clock (frozen, respawned) would otherwise cost the wait limit on every cycle.
      if (in.stamp >= n.min_stamp) in.given_up = false;
      continue;
    }
    if (in.stamp >= n.min_stamp) continue;
    if (timed_out) {
      in.given_up = true;
      if (given_up) given_up->push_back(n.input);
      continue;
    }
    all = false;
  }
  return all;
}

double LockstepInputs::lastStamp(const std::string& input) const {
  const auto it = inputs_.find(input);
  return it == inputs_.end() ? kNever : it->second.stamp;
}

}  // namespace tractor_coop_ros
