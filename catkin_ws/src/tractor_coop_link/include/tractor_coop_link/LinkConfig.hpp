#pragma once

#include <string>

#include "tractor_coop_core/common/YamlRead.hpp"
#include "tractor_coop_link/SecureLink.hpp"

namespace tractor_coop {

/// Everything a link node needs to start: endpoint options plus where to talk and the key file.
struct LinkConfig {
  LinkOptions options;
  std::string lcm_url = "udpm://239.255.76.67:7667?ttl=0";
  std::string key_file;
};

/// Reads the `link` map (layout of config/link.yaml; missing keys keep their defaults, unknown
/// keys are errors) and validates it. Errors name the full parameter path.
LinkConfig readLinkConfig(const YamlReader& link);

}  // namespace tractor_coop
