#include "tractor_coop_ros/Conversions.hpp"

#include <cmath>

namespace tractor_coop_ros {

geometry_msgs::Pose2D toMessage(const tractor_coop::Pose2& pose) {
  geometry_msgs::Pose2D msg;
  msg.x = pose.x;
  msg.y = pose.y;
  msg.theta = pose.yaw;
  return msg;
}

tractor_coop::Pose2 fromMessage(const geometry_msgs::Pose2D& msg) { return {msg.x, msg.y, msg.theta}; }

geometry_msgs::Pose toPose3d(const tractor_coop::Pose2& pose) {
  geometry_msgs::Pose p;
  p.position.x = pose.x;
  p.position.y = pose.y;
  p.position.z = 0.0;
  p.orientation.w = std::cos(0.5 * pose.yaw);
  p.orientation.z = std::sin(0.5 * pose.yaw);
  return p;
}

double yawOf(const geometry_msgs::Quaternion& q) {
  return std::atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z));
}

nav_msgs::Path toPath(const tractor_coop::TractorRoute& route, const std::string& frame_id, const ros::Time& stamp) {
  nav_msgs::Path path;
  path.header.frame_id = frame_id;
  path.header.stamp = stamp;
  for (const auto& seg : route.segments) {
    for (const auto& pt : seg.points) {
      geometry_msgs::PoseStamped ps;
      ps.header = path.header;
      ps.pose = toPose3d(pt.pose());
      path.poses.push_back(ps);
    }
  }
  return path;
}

}  // namespace tractor_coop_ros
