#pragma once

// The shipped tractor configs for the control tests, read the one way the core reads them.

#include <string>

#include "tractor_coop_core/sim/Scenario.hpp"

namespace tractor_coop::test {

/// config/tractors/<id>.yaml of this repository (vehicle, gnss, tracker, footprint).
inline TractorConfig shippedTractor(const std::string& id) {
  return loadTractorConfig(id, id, std::string(TRACTOR_COOP_REPO_DIR) + "/config/tractors/" + id + ".yaml");
}

}  // namespace tractor_coop::test
