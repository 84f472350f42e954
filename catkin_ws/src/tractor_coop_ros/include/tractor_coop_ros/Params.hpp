#pragma once

#include <ros/ros.h>

#include <functional>
#include <string>

#include "tractor_coop_core/common/Validate.hpp"

namespace tractor_coop_ros {

/// Reads a required parameter; a missing one or one of the wrong type throws
/// tractor_coop::InvalidInput naming the fully resolved parameter (never silently defaults).
template <typename T>
T requireParam(const ros::NodeHandle& nh, const std::string& name);

/// Reads an optional parameter: absent -> fallback; present but of the wrong type -> InvalidInput.
template <typename T>
T optionalParam(const ros::NodeHandle& nh, const std::string& name, const T& fallback);

/// Node entry point: runs `body` (which builds the node from validated options and spins) and turns
/// any tractor_coop::InvalidInput or std::exception into one ROS_FATAL and exit code 1, so a bad
/// parameter stops the node before it commands anything.
int runNode(int argc, char** argv, const std::string& node_name,
            const std::function<void(ros::NodeHandle& nh, ros::NodeHandle& pnh)>& body);

}  // namespace tractor_coop_ros
