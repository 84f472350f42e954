#pragma once

#include <ros/ros.h>

#include <string>

#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_link_ros/LinkEndpoint.hpp"
#include "tractor_coop_ros/Params.hpp"

namespace tractor_coop_link_ros {

/// The parameters link_client and link_relay share: their end of the link, the frame of the peer
/// states they republish and how often they repeat a link stop.
struct LinkNodeOptions {
  LinkEndpointOptions endpoint;
  std::string map_frame = "map";  ///< ~map_frame, header frame of republished states
  double hold_period = 0.1;       ///< s (wall), ~hold_period, [0.01, 1]

  /// This end's tractor id ("rt1" for link_client) and the other end's.
  const std::string& self() const { return endpoint.config.options.self_id; }
  const std::string& peer() const { return endpoint.config.options.peer_id; }
};

/// readLinkEndpointOptions, then ~map_frame and ~hold_period (InvalidInput naming it outside
/// [0.01, 1] s).
inline LinkNodeOptions readLinkNodeOptions(const ros::NodeHandle& pnh, const std::string& default_self,
                                           const std::string& default_peer) {
  LinkNodeOptions o;
  o.endpoint = readLinkEndpointOptions(pnh, default_self, default_peer);
  o.map_frame = tractor_coop_ros::optionalParam<std::string>(pnh, "map_frame", o.map_frame);
  o.hold_period = tractor_coop_ros::optionalParam<double>(pnh, "hold_period", o.hold_period);
  tractor_coop::requireInRange(pnh.resolveName("hold_period"), o.hold_period, 0.01, 1.0);
  return o;
}

}  // namespace tractor_coop_link_ros
