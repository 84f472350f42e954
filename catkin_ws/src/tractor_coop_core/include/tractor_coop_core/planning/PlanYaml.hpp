#pragma once

#include <string>

#include "tractor_coop_core/planning/CoveragePlanner.hpp"

namespace tractor_coop {

/// Writes a plan as YAML: its `field` and `planner` maps (the config format), the pass order,
/// the start poses, every route's segments as columns (x, y, yaw, curvature, s, turn_state,
/// direction, speed) and the turn summaries. Doubles are written in their shortest exact form,
/// so planFromYaml(planToYaml(p)) reproduces p bit for bit.
std::string planToYaml(const Plan& plan);

/// Reads planToYaml's output; InvalidInput names the offending path ("routes[1].segments[3].x").
/// The field is rebuilt (and re-validated) from its spec; routes are read as stored.
Plan planFromYaml(const std::string& text);

/// Reads a plan file; InvalidInput names the file when it cannot be opened. A paper-field
/// formation plan (360 kB) takes about 0.8 s here, nearly all of it yaml-cpp's parser.
Plan planFromYamlFile(const std::string& file);

}  // namespace tractor_coop
