#include "tractor_coop_ros/Job.hpp"

#include <utility>

#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_core/sim/BatchSimulator.hpp"

namespace tractor_coop_ros {

Job loadJob(const std::string& param, const std::string& scenario_file) {
  if (scenario_file.empty()) tractor_coop::failInput(param, "\"\"", "must name a scenario file");
  Job job;
  job.scenario = tractor_coop::ScenarioOptions::fromFile(scenario_file);
  const bool formation = job.scenario.mode == tractor_coop::ScenarioOptions::Mode::Formation;
  job.plan = formation ? tractor_coop::planFormation(job.scenario.field, job.scenario.plan)
                       : tractor_coop::planSingle(job.scenario.field, job.scenario.plan);
  // RT1's park-out leg, as the batch simulator drives it (SimOptions::park_out, docs/simulator.md):
  // on adjacent swaths the zones overlap sideways, so RT2 can only finish its last pass beside RT1
  // if RT1 drives on straight past the end of its last pass into the headland.
  const double park_out = tractor_coop::parkOutLength(job.scenario, job.plan);
  for (auto& r : job.plan.routes)
    if (r.tractor_id == "rt1") r = tractor_coop::withParkOut(std::move(r), park_out);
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
