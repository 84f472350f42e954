#include "tractor_coop_link/Clock.hpp"

#include <chrono>
#include <cmath>

namespace tractor_coop {

std::int64_t SteadyClock::nowNs() const {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

void ManualClock::advance(double seconds) { now_ns_.fetch_add(secondsToNs(seconds)); }

std::int64_t secondsToNs(double seconds) {
  return static_cast<std::int64_t>(std::llround(seconds * 1e9));
}

}  // namespace tractor_coop
