#include "tractor_coop_ros/Params.hpp"
#include "tractor_coop_viz/CoopMarkers.hpp"

int main(int argc, char** argv) {
  return tractor_coop_ros::runNode(argc, argv, "coop_markers", [](ros::NodeHandle& nh, ros::NodeHandle& pnh) {
    tractor_coop_viz::CoopMarkers node(nh, tractor_coop_viz::CoopMarkersOptions::fromParams(pnh));
    ros::spin();
  });
}
