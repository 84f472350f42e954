#pragma once

#include <string>

#include "tractor_coop_core/planning/CoveragePlanner.hpp"
#include "tractor_coop_core/sim/Scenario.hpp"

namespace tractor_coop_ros {

/// A field job as every node of both tractors loads it: the scenario (field, planner options,
/// tractors, cooperation) and the plan computed from it. The planner is deterministic, so each
/// node computing it from the same file gets the same routes (nothing else needs to be shipped).
struct Job {
  tractor_coop::ScenarioOptions scenario;
  tractor_coop::Plan plan;

  /// The tractor's config ("rt1" | "rt2"); InvalidInput naming `param` if the job has no such tractor.
  const tractor_coop::TractorConfig& tractor(const std::string& param, const std::string& id) const;
  /// The tractor's route in the plan; InvalidInput naming `param` when absent.
  const tractor_coop::TractorRoute& route(const std::string& param, const std::string& id) const;
};

/// Loads and plans a scenario file; InvalidInput naming `param` (the ROS parameter that gave the
/// file) or the scenario key at fault. In formation mode RT1's route ends with the batch
/// simulator's park-out leg (sim.park_out), so every node drives and judges the same route.
Job loadJob(const std::string& param, const std::string& scenario_file);

}  // namespace tractor_coop_ros
