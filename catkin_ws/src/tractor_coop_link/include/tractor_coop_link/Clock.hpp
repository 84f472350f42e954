#pragma once

#include <atomic>
#include <cstdint>

namespace tractor_coop {

/// Monotonic time source of the link (heartbeat schedule, watchdog, round-trip times), in ns.
/// An interface so tests drive time instead of sleeping.
class Clock {
 public:
  virtual ~Clock() = default;
  virtual std::int64_t nowNs() const = 0;
};

/// std::chrono::steady_clock: what the nodes use.
class SteadyClock : public Clock {
 public:
  std::int64_t nowNs() const override;
};

/// A clock that only moves when told to; safe to read from another thread.
class ManualClock : public Clock {
 public:
  explicit ManualClock(std::int64_t start_ns = 1'000'000'000) : now_ns_(start_ns) {}
  std::int64_t nowNs() const override { return now_ns_.load(); }
  void set(std::int64_t now_ns) { now_ns_.store(now_ns); }
  void advance(double seconds);

 private:
  std::atomic<std::int64_t> now_ns_;
};

/// Seconds to nanoseconds, rounded.
std::int64_t secondsToNs(double seconds);

}  // namespace tractor_coop
