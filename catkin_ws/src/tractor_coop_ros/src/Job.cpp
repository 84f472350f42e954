#include "tractor_coop_ros/Job.hpp"

#include <cmath>

#include "tractor_coop_core/common/Validate.hpp"

namespace tractor_coop_ros {
namespace {

// RT1's park-out leg, as the batch simulator drives it (SimOptions::park_out, docs/simulator.md):
// on adjacent swaths the zones overlap sideways, so RT2 can only finish its last pass beside RT1
// if RT1 drives on straight past the end of its last pass into the headland.
void addParkOut(tractor_coop::TractorRoute& route, double length) {
  if (length <= 0.0 || route.segments.empty() || route.segments.back().points.size() < 2) return;
  std::vector<tractor_coop::TrajectoryPoint>& pts = route.segments.back().points;
  const tractor_coop::TrajectoryPoint last = pts.back();
  const int n = static_cast<int>(std::ceil(length / 0.5));
  for (int i = 1; i <= n; ++i) {
    tractor_coop::TrajectoryPoint p = last;
    const double ds = length * i / n;
    p.x = last.x + ds * std::cos(last.yaw);
    p.y = last.y + ds * std::sin(last.yaw);
    p.s = last.s + ds;
    p.curvature = 0.0;
    pts.push_back(p);
  }
}

}  // namespace

Job loadJob(const std::string& param, const std::string& scenario_file) {
  if (scenario_file.empty()) tractor_coop::failInput(param, "\"\"", "must name a scenario file");
  Job job;
  job.scenario = tractor_coop::ScenarioOptions::fromFile(scenario_file);
  const bool formation = job.scenario.mode == tractor_coop::ScenarioOptions::Mode::Formation;
  job.plan = formation ? tractor_coop::planFormation(job.scenario.field, job.scenario.plan)
                       : tractor_coop::planSingle(job.scenario.field, job.scenario.plan);
  if (formation) {
    const auto& sc = job.scenario;
    const double park_out = sc.sim.park_out >= 0.0 ? sc.sim.park_out
                                                   : sc.rt1.footprint.l_rear + sc.rt2.footprint.l_front +
                                                         sc.cooperation.zoneLimit() + sc.cooperation.zone_hysteresis + 0.5;
    for (auto& r : job.plan.routes)
      if (r.tractor_id == "rt1") addParkOut(r, park_out);
  }
  return job;
}

const tractor_coop::TractorConfig& Job::tractor(const std::string& param, const std::string& id) const {
  if (id == "rt1") return scenario.rt1;
  if (id == "rt2" && scenario.mode == tractor_coop::ScenarioOptions::Mode::Formation) return scenario.rt2;
  tractor_coop::failInput(param, id, "is not a tractor of this job (" + scenario.file + ")");
}

const tractor_coop::TractorRoute& Job::route(const std::string& param, const std::string& id) const {
  for (const auto& r : plan.routes)
    if (r.tractor_id == id) return r;
  tractor_coop::failInput(param, id, "has no route in the plan of " + scenario.file);
}

}  // namespace tractor_coop_ros
