// ecu_stub: the tractor ECU in simulation. Drives a VehiclePlant from the navigator's CAN commands
// (loopback bus or SocketCAN), reports over CAN, and publishes the simulated GNSS/IMU pose.
// Parameters and topics: docs/can.md.
#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/PoseStamped.h>
#include <ros/ros.h>
#include <tractor_coop_msgs/EcuStatus.h>

#include <cmath>
#include <memory>

#include "tractor_coop_can/CandumpLogger.hpp"
#include "tractor_coop_can/EcuStub.hpp"
#include "tractor_coop_can/LoopbackCanBus.hpp"
#include "tractor_coop_can/SocketCanDriver.hpp"
#include "tractor_coop_core/common/YamlRead.hpp"
#include "tractor_coop_core/vehicle/GnssImu.hpp"
#include "tractor_coop_core/vehicle/VehicleParams.hpp"
#include "tractor_coop_core/vehicle/VehiclePlant.hpp"
#include "tractor_coop_ros/Conversions.hpp"
#include "tractor_coop_ros/Job.hpp"
#include "tractor_coop_ros/Params.hpp"
#include "tractor_coop_ros/SimAcknowledger.hpp"

namespace {

using tractor_coop_ros::optionalParam;
using tractor_coop_ros::requireParam;
namespace can = tractor_coop::can;

/// Everything the node needs, read and validated before anything is opened or published.
struct NodeOptions {
  std::string driver;  ///< "loopback" or "socketcan"
  std::string bus;
  can::LoopbackOptions loopback;
  tractor_coop::VehicleParams vehicle;
  tractor_coop::GnssParams gnss;
  tractor_coop::Pose2 start;
  int seed = 1;
  double cycle_period = 0.01;
  can::EcuStubOptions ecu;
  std::string frame_id;
  std::string candump_log;
};

std::uint8_t readAddress(const ros::NodeHandle& pnh, const std::string& name, int fallback) {
  const int v = optionalParam<int>(pnh, name, fallback);
  if (v < 0 || v > 253) tractor_coop::failInput(pnh.resolveName(name), std::to_string(v), "must be a node address 0..253");
  return static_cast<std::uint8_t>(v);
}

NodeOptions readOptions(const ros::NodeHandle& pnh) {
  NodeOptions o;
  o.driver = optionalParam<std::string>(pnh, "driver", "loopback");
  if (o.driver != "loopback" && o.driver != "socketcan") {
    tractor_coop::failInput(pnh.resolveName("driver"), "'" + o.driver + "'", "must be 'loopback' or 'socketcan'");
  }
  o.bus = requireParam<std::string>(pnh, "bus");
  o.loopback.directory = optionalParam<std::string>(pnh, "bus_directory", o.loopback.directory);
  if (pnh.hasParam("scenario_file")) {
    // A job: the tractor's config, its start pose in the plan and the noise seed (rt2: seed + 1,
    // as in the batch simulator) all come from the scenario, so they cannot disagree with it.
    const std::string id = requireParam<std::string>(pnh, "tractor_id");
    const tractor_coop_ros::Job job =
        tractor_coop_ros::loadJob(pnh.resolveName("scenario_file"), requireParam<std::string>(pnh, "scenario_file"));
    const tractor_coop::TractorConfig& tractor = job.tractor(pnh.resolveName("tractor_id"), id);
    o.vehicle = tractor.vehicle;
    o.gnss = tractor.gnss;
    for (std::size_t i = 0; i < job.plan.routes.size(); ++i)
      if (job.plan.routes[i].tractor_id == id) o.start = job.plan.start_poses.at(i);
    o.seed = static_cast<int>(job.scenario.sim.seed) + (id == "rt2" ? 1 : 0);
  } else {
    const auto config = tractor_coop::YamlReader::fromFile(requireParam<std::string>(pnh, "tractor_config"));
    o.vehicle = tractor_coop::VehicleParams::fromYaml(config);
    o.gnss = tractor_coop::GnssParams::fromYaml(config);
    o.start.x = tractor_coop::requireFinite(pnh.resolveName("start_x"), optionalParam<double>(pnh, "start_x", 0.0));
    o.start.y = tractor_coop::requireFinite(pnh.resolveName("start_y"), optionalParam<double>(pnh, "start_y", 0.0));
    o.start.yaw =
        tractor_coop::requireFinite(pnh.resolveName("start_yaw"), optionalParam<double>(pnh, "start_yaw", 0.0));
    o.seed = optionalParam<int>(pnh, "seed", 1);
  }
  o.cycle_period = tractor_coop::requireInRange(pnh.resolveName("cycle_period"),
                                                optionalParam<double>(pnh, "cycle_period", 0.01), 0.001, 0.1);
  // GNSS epochs fall on ECU cycles, so they come exactly every gnss.period like a receiver's: the
  // simulated receiver chain acknowledges the lock step per epoch (next one due at stamp + period).
  const double cycles_per_epoch = o.gnss.period / o.cycle_period;
  if (std::abs(cycles_per_epoch - std::round(cycles_per_epoch)) > 1e-6) {
    tractor_coop::failInput(pnh.resolveName("cycle_period"), tractor_coop::formatValue(o.cycle_period),
                            "must divide the tractor's gnss.period " + tractor_coop::formatValue(o.gnss.period) +
                                " s into whole cycles");
  }
  o.ecu.ecu_address = readAddress(pnh, "ecu_address", can::kTractorEcuAddress);
  o.ecu.navigator_address = readAddress(pnh, "navigator_address", can::kNavigatorAddress);
  o.ecu.command_timeout = tractor_coop::requirePositive(pnh.resolveName("command_timeout"),
                                                        optionalParam<double>(pnh, "command_timeout", 0.3));
  o.ecu.send_machine_selected_speed = optionalParam<bool>(pnh, "send_machine_selected_speed", o.ecu.send_machine_selected_speed);
  o.ecu.send_ground_based_speed = optionalParam<bool>(pnh, "send_ground_based_speed", o.ecu.send_ground_based_speed);
  o.ecu.send_wheel_based_speed = optionalParam<bool>(pnh, "send_wheel_based_speed", o.ecu.send_wheel_based_speed);
  o.ecu.validate(pnh.resolveName(""));
  o.frame_id = optionalParam<std::string>(pnh, "frame_id", "map");
  o.candump_log = optionalParam<std::string>(pnh, "candump_log", "");
  return o;
}

/// Owns the bus, the plant, the sensor model and the ROS handles; one timer runs the ECU cycle.
class EcuStubNode {
 public:
  EcuStubNode(ros::NodeHandle& nh, const NodeOptions& o)
      : options_(o), plant_(o.vehicle, o.start), sensor_(o.gnss, static_cast<std::uint64_t>(o.seed)),
        ack_(nh, o.cycle_period) {
    if (o.driver == "socketcan") {
      bus_ = std::make_unique<can::SocketCanDriver>(o.bus);
    } else {
      bus_ = std::make_unique<can::LoopbackCanDriver>(o.bus, o.loopback);
    }
    bus_->open();  // CanDriverError names the interface: fatal before anything is published
    ecu_ = std::make_unique<can::EcuStub>(*bus_, plant_, o.ecu);
    if (!o.candump_log.empty()) {
      // candump interface names are [A-Za-z0-9_-]: a loopback bus name may contain '.'.
      std::string iface = o.bus.substr(0, 15);
      for (char& c : iface) {
        if (c == '.') c = '_';
      }
      logger_ = std::make_unique<can::CandumpLogger>(o.candump_log, iface);
      ecu_->setFrameTap([this](const can_frame& f) { logger_->log(f); });
    }
    // Latched: a simulated receiver (gnss_sim, a lock-step participant that acknowledges per pose)
    // that connects after the first epoch still gets it, or the clock would wait for it at start.
    gnss_pub_ = nh.advertise<geometry_msgs::PoseStamped>("gnss/pose", 10, true);
    truth_pub_ = nh.advertise<geometry_msgs::PoseStamped>("ground_truth/pose", 10);
    status_pub_ = nh.advertise<tractor_coop_msgs::EcuStatus>("ecu/status", 10);
    timer_ = nh.createTimer(ros::Duration(o.cycle_period), &EcuStubNode::cycle, this);
    setupDiagnostics();
    ROS_INFO("ecu_stub: %s bus '%s', ECU 0x%02X, navigator 0x%02X, command timeout %.3f s", o.driver.c_str(),
             o.bus.c_str(), o.ecu.ecu_address, o.ecu.navigator_address, o.ecu.command_timeout);
  }

 private:
  void cycle(const ros::TimerEvent& event) {
    // Not current_expected: a timer created before the first /clock fires once with a stale time.
    const ros::Time now = tractor_coop_ros::cycleTime(event, options_.cycle_period);
    if (!last_.isZero() && now <= last_) {  // that stale event's regular successor: nothing elapsed
      ack_.done(last_);
      return;
    }
    // The plant starts at the first tick (no step into it): its clock is ROS time since then, so its
    // status frames fall on the navigator's cycles, as the batch simulator's speeds do.
    const bool first = last_.isZero();
    const double dt = first ? 0.0 : (now - last_).toSec();
    last_ = now;
    if (!first) ecu_->step(dt);
    // ROS time of the cycle that took the last valid command (frames are taken at cycle start).
    if (ecu_->lastValidCommandTime() != last_command_plant_) {
      last_command_plant_ = ecu_->lastValidCommandTime();
      last_command_ros_ = now;
    }
    if (ecu_->counters().totalRejected() != rejected_) {
      rejected_ = ecu_->counters().totalRejected();
      ROS_WARN_THROTTLE(5.0, "ecu_stub: %llu CAN frames rejected so far (not applied)",
                        static_cast<unsigned long long>(rejected_));
    }
    if (ecu_->commandsLost() && !was_lost_ && had_commands_) ROS_WARN("ecu_stub: navigator commands lost: stopping");
    had_commands_ = had_commands_ || !ecu_->commandsLost();
    if (ecu_->holding() && hold_started_.isZero()) hold_started_ = now;
    if (!ecu_->holding()) hold_started_ = ros::Time(0);
    was_lost_ = ecu_->commandsLost();
    estopCycle();
    if (ecu_->statusCyclesSent() != status_cycles_) {
      status_cycles_ = ecu_->statusCyclesSent();
      publishStatus(now);
    }
    // Epochs on ROS time in whole nanoseconds: exactly every gnss.period (the plant clock, a sum of
    // doubles, slipped an epoch by a cycle now and then, which a lock-stepped receiver would wait for).
    if (next_gnss_.isZero() || now >= next_gnss_) {
      publish(gnss_pub_, sensor_.measure(plant_.pose()).pose, now);
      publish(truth_pub_, plant_.pose(), now);
      if (next_gnss_.isZero()) next_gnss_ = now;
      while (next_gnss_ <= now) next_gnss_ += ros::Duration(options_.gnss.period);
    }
    if (logger_) logger_->flush();
    ack_.done(now);
  }

  // The ECU's view of its command link, once per CAN status cycle. Plant time maps to ROS time
  // through the current cycle (the plant advances by exactly the elapsed ROS time).
  void publishStatus(const ros::Time& now) {
    tractor_coop_msgs::EcuStatus msg;
    msg.header.stamp = now;
    msg.commands_lost = ecu_->commandsLost();
    msg.holding = ecu_->holding();
    msg.reason = ecu_->holdReason();
    msg.hold_started = hold_started_;
    msg.last_valid_command = last_command_ros_;
    msg.speed = plant_.speed();
    const auto& c = ecu_->counters();
    msg.frames_received = c.accepted + c.totalRejected();
    msg.frames_rejected = c.totalRejected();
    status_pub_.publish(msg);
  }

  // Emergency stop log lines and /diagnostics "ECU" (command age, command-loss timeouts, e-stop).
  void estopCycle() {
    if (ecu_->commandsLost() && !lost_counted_ && had_commands_) ++command_timeouts_;
    lost_counted_ = ecu_->commandsLost();
    if (ecu_->emergencyStopped() != was_estop_) {
      if (ecu_->emergencyStopped())
        ROS_ERROR("ecu_stub: EMERGENCY STOP (stop switch of CAN 0x%02X): braking at max_decel", ecu_->emergencyStopSource());
      else
        ROS_WARN("ecu_stub: emergency stop released by the navigator's permit");
      was_estop_ = ecu_->emergencyStopped();
    }
    updater_->update();
  }

  void setupDiagnostics() {
    updater_ = std::make_unique<diagnostic_updater::Updater>();
    updater_->setHardwareID("ecu_stub " + options_.bus);
    updater_->add("ECU " + options_.bus, [this](diagnostic_updater::DiagnosticStatusWrapper& stat) {
      const double age = last_command_ros_.isZero() ? -1.0 : (ros::Time::now() - last_command_ros_).toSec();
      if (ecu_->emergencyStopped())
        stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "emergency stop");
      else if (ecu_->commandsLost())
        stat.summary(had_commands_ ? diagnostic_msgs::DiagnosticStatus::ERROR : diagnostic_msgs::DiagnosticStatus::WARN,
                     "commands lost");
      else if (ecu_->holding())
        stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "holding: " + ecu_->holdReason());
      else
        stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "driving on commands");
      stat.add("command age s", age);
      stat.add("command timeout s", options_.ecu.command_timeout);
      stat.add("command timeouts", command_timeouts_);
      for (const auto& [name, count] : ecu_->counters().diagnosticRows()) stat.add(name, count);
      stat.add("emergency stop", ecu_->emergencyStopped() ? "engaged" : "released");
    });
  }

  void publish(ros::Publisher& pub, const tractor_coop::Pose2& pose, const ros::Time& stamp) {
    geometry_msgs::PoseStamped msg;
    msg.header.stamp = stamp;
    msg.header.frame_id = options_.frame_id;
    msg.pose = tractor_coop_ros::toPose3d(pose);
    pub.publish(msg);
  }

  NodeOptions options_;
  tractor_coop::VehiclePlant plant_;
  tractor_coop::GnssImuSensor sensor_;
  std::unique_ptr<can::CanDriver> bus_;
  std::unique_ptr<can::EcuStub> ecu_;
  std::unique_ptr<can::CandumpLogger> logger_;
  tractor_coop_ros::SimAcknowledger ack_;
  ros::Publisher gnss_pub_, truth_pub_, status_pub_;
  ros::Timer timer_;
  ros::Time last_;
  ros::Time hold_started_;
  double last_command_plant_ = -1.0;
  ros::Time last_command_ros_;  // 0 = never  // first ECU cycle of the current hold (0 = not holding)
  ros::Time next_gnss_;  // ROS time of the next GNSS epoch (0 = the first cycle is one)
  std::uint64_t rejected_ = 0;
  std::uint64_t status_cycles_ = 0;
  bool was_lost_ = true;
  bool had_commands_ = false;
  std::unique_ptr<diagnostic_updater::Updater> updater_;
  std::uint64_t command_timeouts_ = 0;
  bool lost_counted_ = true;
  bool was_estop_ = false;
};

}  // namespace

int main(int argc, char** argv) {
  return tractor_coop_ros::runNode(argc, argv, "ecu_stub", [](ros::NodeHandle& nh, ros::NodeHandle& pnh) {
    const NodeOptions options = readOptions(pnh);
    EcuStubNode node(nh, options);
    ros::spin();
  });
}
