#pragma once

#include <string>

#include "tractor_coop_core/common/YamlRead.hpp"

namespace tractor_coop {

/// Size of a tractor's safety zone (tractor plus implement), measured from its reference point
/// (base_link, the rear-axle centre): the paper's RT_i.l_width, l_front, l_rear (Eq. 1, 3), in m.
struct TractorFootprint {
  double l_width = 0.0;  ///< full width across the body y axis, centred on base_link
  double l_front = 0.0;  ///< extent ahead of base_link along body +x
  double l_rear = 0.0;   ///< extent behind base_link along body -x

  /// Throws InvalidInput naming "<name>.<field>" unless l_width > 0, l_front >= 0, l_rear >= 0
  /// (all finite) and l_front + l_rear > 0, so a zone always has a non-zero area.
  void validate(const std::string& name) const;
  /// True when validate() would not throw; cheap, for hot paths that throw only on failure.
  bool isValid() const;

  /// Reads the keys l_width, l_front, l_rear of the map `r` and validates them under r.path().
  static TractorFootprint fromYaml(const YamlReader& r);
};

}  // namespace tractor_coop
