// sim_clock: the lock-step simulation clock. Publishes /clock in fixed steps; advances only when
// every live participant has acknowledged on /sim/ack (LockstepBarrier), and no faster than
// `rate` times real time (rate 0 = as fast as the nodes keep up).
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>

#include <cmath>

#include "tractor_coop_msgs/SimAck.h"
#include "tractor_coop_ros/Params.hpp"
#include "tractor_coop_sim/LockstepBarrier.hpp"

namespace {

struct SimClockOptions {
  double step = 0.01;        // s of sim time per tick
  double rate = 0.0;         // real-time factor cap; 0 = unlimited
  double start_time = 1.0;   // s; roscpp treats time 0 as "no clock yet"
  double end_time = 0.0;     // s of sim time after start; 0 = run until shut down
  tractor_coop_sim::LockstepBarrier::Options barrier;

  void validate() const {
    tractor_coop::requireInRange("~step", step, 1e-4, 1.0);
    tractor_coop::requireNonNegative("~rate", rate);
    tractor_coop::requirePositive("~start_time", start_time);
    tractor_coop::requireNonNegative("~end_time", end_time);
    barrier.validate();
  }
};

SimClockOptions readOptions(const ros::NodeHandle& pnh) {
  using tractor_coop_ros::optionalParam;
  SimClockOptions o;
  o.step = optionalParam<double>(pnh, "step", o.step);
  o.rate = optionalParam<double>(pnh, "rate", o.rate);
  o.start_time = optionalParam<double>(pnh, "start_time", o.start_time);
  o.end_time = optionalParam<double>(pnh, "end_time", o.end_time);
  o.barrier.silence_timeout = optionalParam<double>(pnh, "silence_timeout", o.barrier.silence_timeout);
  o.barrier.startup_timeout = optionalParam<double>(pnh, "startup_timeout", o.barrier.startup_timeout);
  if (pnh.hasParam("participants") && !pnh.getParam("participants", o.barrier.participants)) {
    tractor_coop::failInput(pnh.resolveName("participants"), "<not a list of strings>", "must be a list of node names");
  }
  for (auto& p : o.barrier.participants) p = ros::names::resolve(p);
  o.validate();
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  return tractor_coop_ros::runNode(argc, argv, "sim_clock", [](ros::NodeHandle& nh, ros::NodeHandle& pnh) {
    const SimClockOptions opt = readOptions(pnh);
    tractor_coop_sim::LockstepBarrier barrier(opt.barrier, ros::WallTime::now().toSec());

    ros::Publisher clock_pub = nh.advertise<rosgraph_msgs::Clock>("/clock", 1, true);
    ros::Subscriber ack_sub = nh.subscribe<tractor_coop_msgs::SimAck>(
        "/sim/ack", 1000, [&barrier](const tractor_coop_msgs::SimAck::ConstPtr& m) {
          barrier.ack(m->node, m->stamp.toSec(), m->period, ros::WallTime::now().toSec());
        });

    // Integer tick count so sim time has no accumulated rounding.
    long tick = 0;
    auto simTime = [&](long k) { return opt.start_time + static_cast<double>(k) * opt.step; };
    const ros::WallTime wall_start = ros::WallTime::now();
    std::size_t reported_dropped = 0;
    ROS_INFO("sim_clock: step %.4f s, rate %s, %zu participants", opt.step,
             opt.rate > 0 ? std::to_string(opt.rate).c_str() : "unlimited", opt.barrier.participants.size());

    while (ros::ok()) {
      rosgraph_msgs::Clock c;
      c.clock = ros::Time(simTime(tick));
      clock_pub.publish(c);
      if (opt.end_time > 0.0 && simTime(tick) - opt.start_time >= opt.end_time - 1e-9) {
        ROS_INFO("sim_clock: reached end_time %.1f s", opt.end_time);
        break;
      }
      // Wait, handling acks as they come, until the barrier lets the clock move on. While waiting,
      // the same time is re-published now and then so a participant that connected late (or lost
      // its ack) acknowledges again; ROS time does not change, so no timer fires twice.
      ros::WallTime last_publish = ros::WallTime::now();
      for (;;) {
        ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(0.0005));
        if (ros::WallTime::now() - last_publish > ros::WallDuration(0.25)) {
          clock_pub.publish(c);
          last_publish = ros::WallTime::now();
        }
        if (!ros::ok()) return;
        const auto state = barrier.check(simTime(tick), ros::WallTime::now().toSec());
        if (state == tractor_coop_sim::LockstepBarrier::State::MayAdvance) break;
        if (state == tractor_coop_sim::LockstepBarrier::State::StartupTimedOut) {
          std::string names;
          for (const auto& n : barrier.neverSeen()) names += " " + n;
          throw std::runtime_error("participants never acknowledged within ~startup_timeout:" + names);
        }
      }
      const auto dropped = barrier.dropped();
      if (dropped.size() != reported_dropped) {
        for (const auto& n : dropped) ROS_WARN("sim_clock: %s silent, clock goes on without it", n.c_str());
        reported_dropped = dropped.size();
      }
      ++tick;
      if (opt.rate > 0.0) {
        const ros::WallTime due = wall_start + ros::WallDuration(static_cast<double>(tick) * opt.step / opt.rate);
        const ros::WallDuration wait = due - ros::WallTime::now();
        if (wait > ros::WallDuration(0)) wait.sleep();  // pacing to the requested rate, not synchronisation
      }
    }
  });
}
