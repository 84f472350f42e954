// gnss_sim: a simulated RTK-GNSS receiver and IMU for the simulation. Takes the stub ECU's measured
// base_link pose (the core GnssImuSensor's noisy pose) and publishes what a receiver at the
// tractor's antenna and an IMU would: sensor_msgs/NavSatFix around the field datum and
// sensor_msgs/Imu (simulateReceiver, the inverse of GnssPoseConverter), so gnss_input and the
// navigator run on the field's data path. Fault inputs (for the fault tests): ~fix_status (the
// NavSatStatus reported, 2 = RTK fixed) and ~position_offset (a jump of the antenna position, map
// frame, m). A lock-step participant of the sim clock: it acknowledges each epoch once its fix and
// IMU reading are published, so the clock never runs ahead of the receiver chain (docs/faults.md).
// Parameters and topics: docs/deployment.md.
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/Vector3.h>
#include <ros/ros.h>
#include <sensor_msgs/Imu.h>
#include <sensor_msgs/NavSatFix.h>
#include <std_msgs/Int8.h>

#include <mutex>

#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_core/common/YamlRead.hpp"
#include "tractor_coop_core/vehicle/GnssImu.hpp"
#include "tractor_coop_gnss/SimulatedReceiver.hpp"
#include "tractor_coop_ros/Conversions.hpp"
#include "tractor_coop_ros/Params.hpp"
#include "tractor_coop_ros/SimAcknowledger.hpp"

namespace {

using tractor_coop_ros::optionalParam;
using tractor_coop_ros::requireParam;

/// What the node is configured with, validated before anything is published.
struct SimOptions {
  tractor_coop_gnss::GnssInputOptions gnss;
  double epoch = 0.1;            ///< s, the tractor's gnss.period: the ECU publishes a pose every epoch
  double horizontal_std = 0.02;  ///< m, covariance reported with an RTK fix
  double float_std = 0.3;        ///< m, reported when the status is below RTK (a float / plain fix)
  std::string frame_id = "gnss";
};

}  // namespace

int main(int argc, char** argv) {
  return tractor_coop_ros::runNode(argc, argv, "gnss_sim", [](ros::NodeHandle& nh, ros::NodeHandle& pnh) {
    SimOptions o;
    const std::string datum_file = requireParam<std::string>(pnh, "datum_file");
    const std::string tractor_file = requireParam<std::string>(pnh, "tractor_config");
    const tractor_coop::YamlReader tractor = tractor_coop::YamlReader::fromFile(tractor_file);
    o.gnss = tractor_coop_gnss::GnssInputOptions::fromYaml(tractor_coop::YamlReader::fromFile(datum_file), tractor);
    o.epoch = tractor_coop::GnssParams::fromYaml(tractor).period;
    o.horizontal_std = optionalParam<double>(pnh, "horizontal_std", o.horizontal_std);
    tractor_coop::requireInRange(pnh.resolveName("horizontal_std"), o.horizontal_std, 0.001, 10.0);
    o.float_std = optionalParam<double>(pnh, "float_std", o.float_std);
    tractor_coop::requireInRange(pnh.resolveName("float_std"), o.float_std, 0.001, 100.0);
    o.frame_id = optionalParam<std::string>(pnh, "frame_id", o.frame_id);

    const tractor_coop_gnss::GnssPoseConverter geodesy(o.gnss);
    std::mutex mutex;  // the fault: set by the fault subscribers, read by the pose callback
    tractor_coop_gnss::ReceiverFault fault;

    // Latched, like the ECU's pose: gnss_input acknowledges per epoch too, so it must get the first
    // one even when it connects late, or the clock would wait for it at start.
    ros::Publisher fix_pub = nh.advertise<sensor_msgs::NavSatFix>("gnss/fix", 10, true);
    ros::Publisher imu_pub = nh.advertise<sensor_msgs::Imu>("imu/data", 10, true);
    // Under the sim clock: "epoch t done, the next pose is due at t + epoch". Off in the field.
    tractor_coop_ros::SimAcknowledger ack(nh, o.epoch);
    ros::Time last_stamp;  // of the last pose converted
    ros::Subscriber status_sub = pnh.subscribe<std_msgs::Int8>("fix_status", 1, [&](const std_msgs::Int8::ConstPtr& m) {
      if (m->data < -1 || m->data > 2) {
        ROS_ERROR("gnss_sim: ~fix_status %d ignored: must be -1..2 (sensor_msgs/NavSatStatus)", m->data);
        return;
      }
      std::lock_guard<std::mutex> lock(mutex);
      fault.fix_status = m->data;
      ROS_WARN("gnss_sim: reporting fix status %d from now on", m->data);
    });
    ros::Subscriber offset_sub =
        pnh.subscribe<geometry_msgs::Vector3>("position_offset", 1, [&](const geometry_msgs::Vector3::ConstPtr& m) {
          const Eigen::Vector3d v(m->x, m->y, m->z);
          if (!v.allFinite()) {
            ROS_ERROR("gnss_sim: ~position_offset ignored: not finite");
            return;
          }
          std::lock_guard<std::mutex> lock(mutex);
          fault.offset = v;
          ROS_WARN("gnss_sim: antenna position offset [%.2f %.2f %.2f] m from now on", v.x(), v.y(), v.z());
        });
    ros::Subscriber pose_sub = nh.subscribe<geometry_msgs::PoseStamped>(
        "gnss/measured_pose", 10, [&](const geometry_msgs::PoseStamped::ConstPtr& m) {
          if (!last_stamp.isZero() && m->header.stamp <= last_stamp) {  // e.g. the latched one again
            ack.done(last_stamp);
            return;
          }
          if (!last_stamp.isZero() && (m->header.stamp - last_stamp).toSec() > o.epoch + 1e-6) {
            ROS_WARN_THROTTLE(10.0, "gnss_sim: poses %.3f s apart, gnss.period of ~tractor_config is %.3f s: under "
                              "the sim clock each epoch not delivered holds the clock", (m->header.stamp - last_stamp).toSec(),
                              o.epoch);
          }
          last_stamp = m->header.stamp;
          tractor_coop_gnss::ReceiverFault f;
          {
            std::lock_guard<std::mutex> lock(mutex);
            f = fault;
          }
          const double stamp = m->header.stamp.toSec();
          const auto r = tractor_coop_gnss::simulateReceiver(
              geodesy, m->pose.position.x, m->pose.position.y, tractor_coop_ros::yawOf(m->pose.orientation), stamp,
              f.fix_status >= 2 ? o.horizontal_std : o.float_std, f);
          // The IMU first: gnss_input converts a fix with the latest orientation.
          sensor_msgs::Imu imu;
          imu.header.stamp = m->header.stamp;
          imu.header.frame_id = o.frame_id;
          imu.orientation.w = r.imu.orientation.w();
          imu.orientation.x = r.imu.orientation.x();
          imu.orientation.y = r.imu.orientation.y();
          imu.orientation.z = r.imu.orientation.z();
          imu.orientation_covariance[0] = imu.orientation_covariance[4] = imu.orientation_covariance[8] = 1e-5;
          imu.angular_velocity_covariance[0] = -1.0;  // REP 145: not given
          imu.linear_acceleration_covariance[0] = -1.0;
          imu_pub.publish(imu);
          sensor_msgs::NavSatFix fix;
          fix.header.stamp = m->header.stamp;
          fix.header.frame_id = o.frame_id;
          fix.status.status = static_cast<std::int8_t>(r.fix.status);
          fix.status.service = sensor_msgs::NavSatStatus::SERVICE_GPS;
          fix.latitude = r.fix.latitude_deg;
          fix.longitude = r.fix.longitude_deg;
          fix.altitude = r.fix.altitude;
          fix.position_covariance[0] = r.fix.variance_east;
          fix.position_covariance[4] = r.fix.variance_north;
          fix.position_covariance[8] = 4.0 * r.fix.variance_east;  // vertical: about twice the horizontal std
          fix.position_covariance_type = sensor_msgs::NavSatFix::COVARIANCE_TYPE_DIAGONAL_KNOWN;
          fix_pub.publish(fix);
          ack.done(m->header.stamp);  // after publishing: gnss_input gets the epoch before the clock passes it
        });
    ROS_INFO("gnss_sim: datum %.8f, %.8f, map x axis %.2f deg from east, antenna [%.2f %.2f %.2f] m",
             o.gnss.datum_latitude_deg, o.gnss.datum_longitude_deg, o.gnss.map_yaw * 180.0 / M_PI,
             o.gnss.antenna_offset.x(), o.gnss.antenna_offset.y(), o.gnss.antenna_offset.z());
    ros::spin();
  });
}
