// rostest node (gnss_lockstep.test): gnss_sim and gnss_input as lock-step participants of the real
// sim_clock. Plays the stub ECU: acknowledges every /clock tick (0.05 s) and publishes a measured
// pose (latched, like the ECU) every GNSS epoch before acknowledging it. C++ on purpose: like the
// navigator, one roscpp poll thread reads every socket in arrival order, so "the pose came before
// this clock tick" is observed as the navigator would observe it (rospy's per-topic threads are not).
#include <geometry_msgs/PoseStamped.h>
#include <gtest/gtest.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <rosgraph_msgs/Clock.h>

#include <algorithm>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "tractor_coop_core/common/YamlRead.hpp"
#include "tractor_coop_core/vehicle/GnssImu.hpp"
#include "tractor_coop_msgs/SimAck.h"
#include "tractor_coop_ros/LockstepCycle.hpp"

namespace {

constexpr double kTick = 0.05;        // s, sim_clock ~step and the played ECU's cycle
constexpr double kPoseTimeout = 0.5;  // s, the navigator's ~pose_timeout (and gnss_input's ~fix_timeout)

/// What the played ECU saw, in the order its single callback queue delivered it.
struct Observed {
  std::vector<ros::Time> clocks;                           // distinct /clock times
  std::vector<ros::Time> epochs;                           // stamps of the measured poses played
  std::map<ros::Time, ros::Time> pose_after_clock;         // gnss/pose stamp -> last /clock before it
  std::map<std::string, std::vector<tractor_coop_msgs::SimAck>> acks;  // of gnss_sim, gnss_input
  std::vector<std::pair<ros::Time, ros::Time>> cycles;    // the played navigator's cycle -> pose it ran with
};

TEST(GnssLockstep, ChainAcknowledgesEveryEpochAndThePoseComesBeforeTheNextEpoch) {
  ros::NodeHandle nh, pnh("~");
  const int n_epochs = pnh.param("epochs", 200);
  std::string tractor_config;
  ASSERT_TRUE(nh.getParam("gnss_sim/tractor_config", tractor_config));
  const double epoch = tractor_coop::GnssParams::fromYaml(tractor_coop::YamlReader::fromFile(tractor_config)).period;
  const ros::Duration epoch_d(epoch);
  const std::string sim_node = ros::names::resolve("gnss_sim"), input_node = ros::names::resolve("gnss_input");
  // true: the played navigator's cycle at each epoch waits for that epoch's pose, as the navigator does
  // (LockstepCycle, ~lockstep_pose); false: it runs on whatever pose it has, the old order.
  const bool navigator_waits = pnh.param("navigator_waits", true);

  Observed o;
  ros::Time next_epoch;
  ros::Publisher pose_pub = nh.advertise<geometry_msgs::PoseStamped>("gnss/measured_pose", 10, true);
  ros::Publisher ack_pub = nh.advertise<tractor_coop_msgs::SimAck>("/sim/ack", 10);
  ros::Time last_acked;
  const auto ack = [&](const ros::Time& t) {
    last_acked = t;
    tractor_coop_msgs::SimAck a;
    a.node = ros::this_node::getName();
    a.stamp = t;
    a.period = kTick;
    ack_pub.publish(a);
  };
  ros::Subscriber ack_sub = nh.subscribe<tractor_coop_msgs::SimAck>(
      "/sim/ack", 1000, [&](const tractor_coop_msgs::SimAck::ConstPtr& m) {
        if (m->node == sim_node || m->node == input_node) o.acks[m->node].push_back(*m);
      });
  // The played navigator (this node is one participant: ECU and navigator): its cycle at an epoch runs
  // on the latest gnss/pose and acknowledges the tick; waiting, only once that epoch's pose is in.
  ros::Time last_pose;
  tractor_coop_ros::LockstepCycle navigator(
      nh, navigator_waits,
      [&](const ros::Time& t) {
        return std::vector<tractor_coop_ros::LockstepNeed>{{"gnss/pose", t.toSec() - epoch + 1e-6}};
      },
      [&](const ros::Time& t) {
        o.cycles.emplace_back(t, last_pose);
        ack(t);
      },
      30.0);
  ros::Subscriber pose_sub =
      nh.subscribe<geometry_msgs::PoseStamped>("gnss/pose", 1000, [&](const geometry_msgs::PoseStamped::ConstPtr& m) {
        o.pose_after_clock.emplace(m->header.stamp, o.clocks.empty() ? ros::Time() : o.clocks.back());
        last_pose = m->header.stamp;
        navigator.received("gnss/pose", m->header.stamp);
      });
  bool chain_started = false;  // gnss_input publishes once its recover_epochs good fixes are in
  ros::Subscriber clock_sub = nh.subscribe<rosgraph_msgs::Clock>("/clock", 1000, [&](const rosgraph_msgs::Clock::ConstPtr& m) {
    const ros::Time t = m->clock;
    // Hold the start (the clock re-publishes its first time) until this node hears both nodes' acks
    // and gnss_input's pose, so none of their messages is missed here.
    if (o.clocks.empty() && (ack_sub.getNumPublishers() < 3 || pose_sub.getNumPublishers() < 1)) return;
    if (!o.clocks.empty() && t <= o.clocks.back()) {  // re-published while the clock waits: ours may be lost
      if (!last_acked.isZero()) ack(last_acked);  // never the tick of a cycle still waiting
      return;
    }
    o.clocks.push_back(t);
    if (next_epoch.isZero()) next_epoch = t;
    if (t >= next_epoch && static_cast<int>(o.epochs.size()) < n_epochs) {
      o.epochs.push_back(t);
      next_epoch = t + epoch_d;
      geometry_msgs::PoseStamped p;
      p.header.stamp = t;
      p.header.frame_id = "map";
      p.pose.position.x = 10.0 + 0.1 * static_cast<double>(o.epochs.size());  // 1 m/s along the rows
      p.pose.position.y = 5.0;
      p.pose.orientation.w = 1.0;
      pose_pub.publish(p);
      if (chain_started || !last_pose.isZero()) {
        chain_started = true;
        navigator.due(t);  // acknowledges the tick once the cycle ran
        return;
      }
    }
    ack(t);
  });

  // Until every epoch is played, both nodes acknowledged the last one and the clock reached the
  // epoch after it (where it then waits for them: no more poses come). Polled, wall deadline.
  const auto done = [&] {
    if (static_cast<int>(o.epochs.size()) < n_epochs || o.clocks.back() < o.epochs.back() + epoch_d) return false;
    for (const std::string& n : {sim_node, input_node})
      if (o.acks[n].empty() || o.acks[n].back().stamp < o.epochs.back()) return false;
    return true;
  };
  const ros::WallTime deadline = ros::WallTime::now() + ros::WallDuration(60.0);
  while (ros::ok() && !done() && ros::WallTime::now() < deadline) {
    ros::getGlobalCallbackQueue()->callAvailable(ros::WallDuration(0.01));
  }
  ASSERT_TRUE(done()) << "the clock did not run through " << n_epochs << " epochs with the chain acknowledging: "
                      << o.epochs.size() << " epochs played, acks " << o.acks[sim_node].size() << " (gnss_sim), "
                      << o.acks[input_node].size() << " (gnss_input)";

  // Each node acknowledges exactly the epochs (none skipped, none invented), next one due an epoch later.
  for (const std::string& n : {sim_node, input_node}) {
    std::set<ros::Time> stamps;
    for (const auto& a : o.acks[n]) {
      stamps.insert(a.stamp);
      EXPECT_NEAR(a.period, epoch, 1e-9) << n << ": ack period is not the tractor's gnss.period";
    }
    EXPECT_EQ(std::vector<ros::Time>(stamps.begin(), stamps.end()), o.epochs) << n << ": acknowledged stamps";
  }
  // gnss_input publishes once recover_epochs good fixes are in; from its first pose on, every epoch.
  ASSERT_FALSE(o.pose_after_clock.empty()) << "no gnss/pose";
  std::vector<ros::Time> expected, poses;
  for (const ros::Time& e : o.epochs)
    if (e >= o.pose_after_clock.begin()->first) expected.push_back(e);
  int late = 0;
  double worst = 0.0;
  for (const auto& kv : o.pose_after_clock) {
    poses.push_back(kv.first);
    const double lag = kv.second.isZero() ? 0.0 : (kv.second - kv.first).toSec();
    worst = std::max(worst, lag);
    if (lag >= epoch - 1e-9) ++late;
    ROS_INFO_COND(lag >= epoch - 1e-9, "pose of %.2f s arrived after the clock reached %.2f s", kv.first.toSec(), kv.second.toSec());
  }
  EXPECT_EQ(poses, expected) << "gnss/pose missing for some epochs or stamped off them";
  // The barrier holds the clock until gnss_input has published an epoch's pose; roscpp then writes
  // the pose and the ack from its poll thread in either order. The navigator's own receipt is what
  // orders it (below); the arrival lag stays within ~pose_timeout either way.
  EXPECT_LT(worst, kPoseTimeout) << "a pose arrived " << worst << " s after its epoch (navigator ~pose_timeout "
                                 << kPoseTimeout << " s)";
  // The navigator's cycle at each epoch ran on that epoch's pose: the last write of the chain is in
  // the lock step (its receipt holds the clock). Running on what it had, 0-2 cycles of ~190 per run
  // took the pose of the epoch before.
  ASSERT_GT(o.cycles.size(), 100u) << "the played navigator ran too few cycles";
  int stale_cycles = 0;
  for (const auto& c : o.cycles) {
    if (c.second != c.first) ++stale_cycles;
    ROS_INFO_COND(c.second != c.first, "navigator cycle at %.2f s ran on the pose of %.2f s", c.first.toSec(),
                  c.second.toSec());
  }
  EXPECT_EQ(stale_cycles, 0) << "navigator cycles not on their epoch's pose, of " << o.cycles.size();
  ROS_INFO("gnss_lockstep_check: %zu epochs, %zu poses, %d late, worst %.2f s, %zu navigator cycles, %d stale, "
           "clock %.2f .. %.2f s", o.epochs.size(), poses.size(), late, worst, o.cycles.size(), stale_cycles,
           o.clocks.front().toSec(), o.clocks.back().toSec());
}

}  // namespace

int main(int argc, char** argv) {
  testing::InitGoogleTest(&argc, argv);
  ros::init(argc, argv, "gnss_lockstep_check");
  return RUN_ALL_TESTS();
}
