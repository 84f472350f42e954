// gnss_input: the tractor's RTK-GNSS receiver and IMU as the navigator's pose input. NavSatFix +
// Imu -> gnss/pose (base_link in the map frame, GnssPoseConverter); a degraded fix publishes no
// pose (the navigator holds the tractor after its pose_timeout), gnss/degraded = true and
// gnss/degraded_reason says why; diagnostics on /diagnostics. Under the sim clock (simulation with
// gnss_sim) a lock-step participant: it acknowledges an epoch once it has taken both its fix and its
// IMU reading, so the navigator's next cycle has that epoch's pose. Parameters and topics: docs/deployment.md.
#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/PoseStamped.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>
#include <std_msgs/Bool.h>
#include <std_msgs/String.h>

#include <algorithm>
#include <mutex>

#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_core/common/YamlRead.hpp"
#include "tractor_coop_core/vehicle/GnssImu.hpp"
#include "tractor_coop_gnss/GnssPoseConverter.hpp"
#include "tractor_coop_ros/Params.hpp"
#include "tractor_coop_ros/SimAcknowledger.hpp"

namespace {

using tractor_coop_ros::optionalParam;
using tractor_coop_ros::requireParam;

tractor_coop_gnss::FixSample toSample(const sensor_msgs::NavSatFix& m) {
  tractor_coop_gnss::FixSample s;
  s.stamp = m.header.stamp.toSec();
  s.status = m.status.status;
  s.latitude_deg = m.latitude;
  s.longitude_deg = m.longitude;
  s.altitude = m.altitude;
  s.covariance_known = m.position_covariance_type != sensor_msgs::NavSatFix::COVARIANCE_TYPE_UNKNOWN;
  s.variance_east = m.position_covariance[0];
  s.variance_north = m.position_covariance[4];
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  return tractor_coop_ros::runNode(argc, argv, "gnss_input", [](ros::NodeHandle& nh, ros::NodeHandle& pnh) {
    const std::string datum_file = requireParam<std::string>(pnh, "datum_file");
    const std::string tractor_file = requireParam<std::string>(pnh, "tractor_config");
    const tractor_coop::YamlReader tractor = tractor_coop::YamlReader::fromFile(tractor_file);
    const auto options =
        tractor_coop_gnss::GnssInputOptions::fromYaml(tractor_coop::YamlReader::fromFile(datum_file), tractor);
    // Sim only (the field reads nothing more): the receiver epoch, after which the next fix is due.
    const double epoch = ros::Time::isSimTime() ? tractor_coop::GnssParams::fromYaml(tractor).period : 0.0;
    const std::string map_frame = optionalParam<std::string>(pnh, "map_frame", "map");
    const double fix_timeout = optionalParam<double>(pnh, "fix_timeout", 0.5);
    tractor_coop::requireInRange(pnh.resolveName("fix_timeout"), fix_timeout, 0.05, 10.0);
    const std::string hardware_id = optionalParam<std::string>(pnh, "hardware_id", ros::this_node::getNamespace() + " gnss");

    tractor_coop_gnss::GnssPoseConverter converter(options);
    std::mutex mutex;  // converter and status: subscription callbacks and the timer
    tractor_coop_gnss::PoseResult last;
    ros::Time last_fix_time;  // ROS time: wall time in the field, the sim clock in simulation
    bool have_fix = false;
    bool degraded_published = false;
    bool first_degraded_message = true;
    std::uint64_t fixes = 0;

    ros::Publisher pose_pub = nh.advertise<geometry_msgs::PoseStamped>("gnss/pose", 10);
    // Does nothing in the field (no /use_sim_time). An epoch is done when its fix and its IMU reading
    // are both taken (they come on two topics, in either order).
    tractor_coop_ros::SimAcknowledger ack(nh, epoch);
    ros::Time fix_stamp, imu_stamp;  // of the last fix and IMU reading taken
    const auto epochDone = [&] {
      if (!fix_stamp.isZero() && !imu_stamp.isZero()) ack.done(std::min(fix_stamp, imu_stamp));
    };
    ros::Publisher degraded_pub = nh.advertise<std_msgs::Bool>("gnss/degraded", 1, true);
    ros::Publisher reason_pub = nh.advertise<std_msgs::String>("gnss/degraded_reason", 1, true);
    std::string reason_published;
    const auto publishDegraded = [&](bool degraded, const std::string& reason) {
      // The reason on every change ("" when good); the recovery count is one reason, not ten.
      std::string why;
      if (degraded) why = reason.rfind("recovering", 0) == 0 ? "recovering" : reason;
      if (first_degraded_message || why != reason_published) {
        std_msgs::String r;
        r.data = why;
        reason_pub.publish(r);
        reason_published = why;
      }
      if (!first_degraded_message && degraded == degraded_published) return;
      first_degraded_message = false;
      degraded_published = degraded;
      std_msgs::Bool b;
      b.data = degraded;
      degraded_pub.publish(b);
      if (degraded)
        ROS_WARN("gnss_input: degraded: %s: no pose published, the navigator holds the tractor", reason.c_str());
      else
        ROS_INFO("gnss_input: fix good: publishing the pose again");
    };
    publishDegraded(true, "no fix yet");

    diagnostic_updater::Updater updater(nh, pnh);
    updater.setHardwareID(hardware_id);
    updater.add("GNSS", [&](diagnostic_updater::DiagnosticStatusWrapper& stat) {
      std::lock_guard<std::mutex> lock(mutex);
      if (!have_fix)
        stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "no fix received");
      else if (last.degraded)
        stat.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "degraded: " + last.reason);
      else
        stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "RTK pose");
      stat.add("fixes", fixes);
      stat.add("fixes degraded", converter.fixesDegraded());
      stat.add("x", last.position.x());
      stat.add("y", last.position.y());
      stat.add("yaw", last.yaw);
    });

    ros::Subscriber imu_sub = nh.subscribe<sensor_msgs::Imu>("imu/data", 50, [&](const sensor_msgs::Imu::ConstPtr& m) {
      std::lock_guard<std::mutex> lock(mutex);
      imu_stamp = std::max(imu_stamp, m->header.stamp);
      if (m->orientation_covariance[0] >= 0.0) {  // REP 145: -1 = this IMU gives no orientation
        tractor_coop_gnss::ImuSample s;
        s.stamp = m->header.stamp.toSec();
        s.orientation = Eigen::Quaterniond(m->orientation.w, m->orientation.x, m->orientation.y, m->orientation.z);
        converter.onImu(s);
      }
      epochDone();
    });
    ros::Subscriber fix_sub =
        nh.subscribe<sensor_msgs::NavSatFix>("gnss/fix", 10, [&](const sensor_msgs::NavSatFix::ConstPtr& m) {
          std::lock_guard<std::mutex> lock(mutex);
          fix_stamp = std::max(fix_stamp, m->header.stamp);
          last = converter.onFix(toSample(*m));
          have_fix = true;
          ++fixes;
          last_fix_time = ros::Time::now();
          if (last_fix_time.isZero()) last_fix_time = m->header.stamp;  // sim time not received yet
          publishDegraded(last.degraded, last.reason);
          if (last.degraded) {
            epochDone();
            return;
          }
          geometry_msgs::PoseStamped p;
          p.header.stamp = m->header.stamp;
          p.header.frame_id = map_frame;
          p.pose.position.x = last.position.x();
          p.pose.position.y = last.position.y();
          p.pose.position.z = last.position.z();
          p.pose.orientation.x = last.orientation.x();
          p.pose.orientation.y = last.orientation.y();
          p.pose.orientation.z = last.orientation.z();
          p.pose.orientation.w = last.orientation.w();
          pose_pub.publish(p);
          epochDone();  // after publishing: the navigator has the pose before the clock passes the epoch
        });
    // A receiver that falls silent is degraded too (the navigator's own pose timeout stops it anyway).
    // On ROS time, so a paused sim clock is not a silent receiver.
    ros::Timer watchdog = nh.createTimer(ros::Duration(fix_timeout / 2.0), [&](const ros::TimerEvent&) {
      std::lock_guard<std::mutex> lock(mutex);
      if (have_fix && (ros::Time::now() - last_fix_time).toSec() > fix_timeout) {
        last.degraded = true;
        last.reason = "no fix for more than " + tractor_coop::formatValue(fix_timeout) + " s";
        publishDegraded(true, last.reason);
      }
    });
    ros::WallTimer diag_timer =
        nh.createWallTimer(ros::WallDuration(0.5), [&](const ros::WallTimerEvent&) { updater.force_update(); });

    ROS_INFO("gnss_input: datum %.8f, %.8f, %.2f m, map x axis %.2f deg from east, antenna [%.2f %.2f %.2f] m, "
             "min fix status %d",
             options.datum_latitude_deg, options.datum_longitude_deg, options.datum_altitude,
             options.map_yaw * 180.0 / M_PI, options.antenna_offset.x(), options.antenna_offset.y(),
             options.antenna_offset.z(), options.min_fix_status);
    ros::spin();
  });
}
