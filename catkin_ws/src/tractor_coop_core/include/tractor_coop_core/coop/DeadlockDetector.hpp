#pragma once

#include <stdexcept>
#include <string>

#include <Eigen/Core>

#include "tractor_coop_core/common/YamlRead.hpp"

namespace tractor_coop {

/// Thrown when both tractors have stood still for longer than the deadlock timeout: the cooperation
/// logic has stalled and the run must fail loudly rather than wait forever.
class DeadlockError : public std::runtime_error {
 public:
  explicit DeadlockError(const std::string& what) : std::runtime_error(what) {}
};

/// Deadlock detector options.
struct DeadlockOptions {
  double timeout = 60.0;       ///< s without either tractor moving; the paper's longest wait is 40.8 s
  double move_epsilon = 0.2;   ///< m a tractor must move to count as moving (above GNSS noise)
  bool throw_on_deadlock = true;  ///< TurningCooperation throws DeadlockError (else it reports and stops both)

  void validate(const std::string& name = "deadlock") const;
  /// Keys timeout, move_epsilon, throw_on_deadlock (all optional). Validated.
  static DeadlockOptions fromYaml(const YamlReader& r);
};

/// Watches both tractors' positions: deadlocked once neither has moved more than move_epsilon from
/// where it was when the watch (re)started for timeout seconds. Finished tractors count as still;
/// when both are finished there is nothing to watch. Latches once fired. Time is the sum of dt.
class DeadlockDetector {
 public:
  explicit DeadlockDetector(const DeadlockOptions& options);

  /// Feeds one cycle; returns true once deadlocked (and from then on).
  bool update(double dt, const Eigen::Vector2d& rt1, const Eigen::Vector2d& rt2, bool rt1_done, bool rt2_done);
  bool deadlocked() const { return deadlocked_; }
  double stillTime() const { return still_time_; }  ///< s since either tractor last moved
  void reset();

 private:
  DeadlockOptions options_;
  bool started_ = false;
  bool deadlocked_ = false;
  double still_time_ = 0.0;
  Eigen::Vector2d ref1_{0.0, 0.0};
  Eigen::Vector2d ref2_{0.0, 0.0};
};

}  // namespace tractor_coop
