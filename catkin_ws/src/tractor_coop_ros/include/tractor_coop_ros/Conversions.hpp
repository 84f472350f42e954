#pragma once

#include <geometry_msgs/Pose.h>
#include <geometry_msgs/Pose2D.h>
#include <nav_msgs/Path.h>

#include "tractor_coop_core/common/Pose2.hpp"
#include "tractor_coop_core/planning/Trajectory.hpp"

namespace tractor_coop_ros {

/// Core pose <-> message, lossless (round-trip tested).
geometry_msgs::Pose2D toMessage(const tractor_coop::Pose2& pose);
tractor_coop::Pose2 fromMessage(const geometry_msgs::Pose2D& msg);

/// Planar pose as a 3D pose (z = 0, yaw about +z).
geometry_msgs::Pose toPose3d(const tractor_coop::Pose2& pose);
/// Yaw of a 3D pose's orientation (roll and pitch ignored).
double yawOf(const geometry_msgs::Quaternion& q);

/// A tractor's whole route as nav_msgs/Path in `frame_id`, every trajectory point in order.
nav_msgs::Path toPath(const tractor_coop::TractorRoute& route, const std::string& frame_id, const ros::Time& stamp);

}  // namespace tractor_coop_ros
