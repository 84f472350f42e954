// tractor_coop_job: launch-time helper of the simulation. `check FILE` loads and plans a scenario
// exactly as the nodes will (tractor_coop_ros::loadJob) and prints what it found or the error;
// `start-pose FILE ID` prints the tractor's planned start pose as private-parameter arguments for
// the stub ECU (_start_x:=... _start_y:=... _start_yaw:=...). Exit 0 ok, 2 bad usage or input.
#include <cstdio>
#include <exception>
#include <iostream>
#include <string>

#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_ros/Job.hpp"

namespace {

int usage(std::ostream& out, int rc) {
  out << "usage: tractor_coop_job check FILE\n"
         "       tractor_coop_job start-pose FILE rt1|rt2\n";
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc >= 2 && (std::string(argv[1]) == "-h" || std::string(argv[1]) == "--help")) return usage(std::cout, 0);
  if (argc < 3) return usage(std::cerr, 2);
  const std::string cmd = argv[1];
  const std::string file = argv[2];
  try {
    if (cmd == "check" && argc == 3) {
      const tractor_coop_ros::Job job = tractor_coop_ros::loadJob("--scenario", file);
      std::size_t passes = 0;
      for (const auto& r : job.plan.routes)
        for (const auto& s : r.segments) passes += s.kind == tractor_coop::Segment::Kind::Pass ? 1 : 0;
      std::cout << "scenario " << job.scenario.name << ": " << tractor_coop::toString(job.scenario.mode) << ", "
                << job.plan.routes.size() << " route(s), " << passes << " passes, "
                << job.scenario.field.swaths().size() << " swaths\n";
      return 0;
    }
    if (cmd == "start-pose" && argc == 4) {
      const tractor_coop_ros::Job job = tractor_coop_ros::loadJob("--scenario", file);
      const std::string id = argv[3];
      for (std::size_t i = 0; i < job.plan.routes.size(); ++i) {
        if (job.plan.routes[i].tractor_id != id) continue;
        const tractor_coop::Pose2& p = job.plan.start_poses.at(i);
        std::printf("_start_x:=%.17g _start_y:=%.17g _start_yaw:=%.17g\n", p.x, p.y, p.yaw);
        return 0;
      }
      std::cerr << "tractor_coop_job: " << id << " has no route in " << file << "\n";
      return 2;
    }
    return usage(std::cerr, 2);
  } catch (const std::exception& e) {
    std::cerr << "tractor_coop_job: " << file << ": " << e.what() << "\n";
    return 2;
  }
}
