#pragma once

// For tests only (header-only, no gtest dependency): validation tests assert the exact message a
// bad input produces, since the message is the user's interface (it names the parameter and value).

#include <functional>
#include <string>

#include "tractor_coop_core/common/Validate.hpp"

namespace tractor_coop {
namespace test_support {

/// The InvalidInput message thrown by f, or "<no error>" when f returns normally.
inline std::string errorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "<no error>";
}

}  // namespace test_support
}  // namespace tractor_coop
