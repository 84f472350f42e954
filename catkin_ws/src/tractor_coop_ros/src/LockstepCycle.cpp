#include "tractor_coop_ros/LockstepCycle.hpp"

#include <ros/callback_queue.h>

#include <boost/make_shared.hpp>

namespace tractor_coop_ros {

namespace {

/// One function call on a callback queue.
class FunctionCall : public ros::CallbackInterface {
 public:
  explicit FunctionCall(std::function<void()> f) : f_(std::move(f)) {}
  CallResult call() override {
    f_();
    return Success;
  }

 private:
  std::function<void()> f_;
};

}  // namespace

LockstepCycle::LockstepCycle(ros::NodeHandle& nh, bool enabled, Needs needs, Run run, double give_up_after)
    : enabled_(enabled && ros::Time::isSimTime()), needs_(std::move(needs)), run_(std::move(run)), inputs_(give_up_after) {
  if (!enabled_) return;
  // Gives up on a silent input while a cycle waits (the spinner is idle then: nothing else wakes it).
  give_up_timer_ = nh.createWallTimer(ros::WallDuration(0.05), [this](const ros::WallTimerEvent&) {
    if (pending_) tryRun(false);
  });
}

void LockstepCycle::due(const ros::Time& t) {
  if (!enabled_) {
    run_(t);
    return;
  }
  if (pending_ && *pending_ == t) return;  // the same cycle again (a timer's stale first event's successor)
  if (pending_) tryRun(true);
  pending_ = t;
  inputs_.beginWait(ros::WallTime::now().toSec());
  tryRun(false);
}

void LockstepCycle::received(const std::string& input, const ros::Time& stamp) {
  if (!enabled_) return;
  inputs_.received(input, stamp.toSec());
  if (pending_) tryRun(false);
}

void LockstepCycle::post(const std::string& input, const ros::Time& stamp) {
  if (!enabled_) return;
  ros::getGlobalCallbackQueue()->addCallback(
      boost::make_shared<FunctionCall>([this, input, stamp] { received(input, stamp); }));
}

void LockstepCycle::tryRun(bool force) {
  const ros::Time t = *pending_;
  std::vector<std::string> given_up;
  const bool ready = inputs_.ready(needs_(t), ros::WallTime::now().toSec(), &given_up);
  for (const std::string& in : given_up)
    ROS_WARN("%s: no %s for the cycle at %.2f s within the wait limit: going on without it until it comes again",
             ros::this_node::getName().c_str(), in.c_str(), t.toSec());
  if (!ready && !force) return;
  pending_.reset();
  run_(t);
}

}  // namespace tractor_coop_ros
