#include "tractor_coop_core/coop/DeadlockDetector.hpp"

#include "tractor_coop_core/common/Validate.hpp"

namespace tractor_coop {

void DeadlockOptions::validate(const std::string& name) const {
  requirePositive(name + ".timeout", timeout);
  requirePositive(name + ".move_epsilon", move_epsilon);
}

DeadlockOptions DeadlockOptions::fromYaml(const YamlReader& r) {
  r.rejectUnknownKeys({"timeout", "move_epsilon", "throw_on_deadlock"});
  DeadlockOptions o;
  // Longer than any cooperative wait (the circle model's are about 50 s), shorter than an hour.
  o.timeout = r.getDoubleIn("timeout", 10.0, 3600.0, o.timeout);
  // Above GNSS noise, below a tractor length.
  o.move_epsilon = r.getDoubleIn("move_epsilon", 0.01, 5.0, o.move_epsilon);
  o.throw_on_deadlock = r.getBool("throw_on_deadlock", o.throw_on_deadlock);
  o.validate(r.path());
  return o;
}

DeadlockDetector::DeadlockDetector(const DeadlockOptions& options) : options_(options) {
  options_.validate("deadlock");
}

void DeadlockDetector::reset() {
  started_ = false;
  deadlocked_ = false;
  still_time_ = 0.0;
}

bool DeadlockDetector::update(double dt, const Eigen::Vector2d& rt1, const Eigen::Vector2d& rt2, bool rt1_done,
                              bool rt2_done) {
  requirePositive("dt", dt);
  requireFinite("rt1.x", rt1.x());
  requireFinite("rt1.y", rt1.y());
  requireFinite("rt2.x", rt2.x());
  requireFinite("rt2.y", rt2.y());
  if (deadlocked_) return true;
  if (rt1_done && rt2_done) {  // the run is over: standing still is expected
    started_ = false;
    still_time_ = 0.0;
    return false;
  }
  // Displacement from a reference rather than speed: robust to GNSS noise and creeping.
  const bool moved = started_ && ((rt1 - ref1_).norm() > options_.move_epsilon ||
                                  (rt2 - ref2_).norm() > options_.move_epsilon);
  if (!started_ || moved) {
    started_ = true;
    ref1_ = rt1;
    ref2_ = rt2;
    still_time_ = 0.0;
    return false;
  }
  still_time_ += dt;
  deadlocked_ = still_time_ >= options_.timeout;
  return deadlocked_;
}

}  // namespace tractor_coop
