#include "tractor_coop_core/common/CommandLine.hpp"

#include "tractor_coop_core/common/Validate.hpp"

namespace tractor_coop {

std::uint64_t parseUnsignedArg(const std::string& option, const std::string& text, std::uint64_t max) {
  const std::string range = "must be an integer in [0, " + std::to_string(max) + "]";
  if (text.empty()) failInput(option, "\"\"", range);
  std::uint64_t v = 0;
  for (const char c : text) {
    if (c < '0' || c > '9') failInput(option, text, range + " (decimal digits only)");
    const std::uint64_t digit = static_cast<std::uint64_t>(c - '0');
    // Refuse before the multiplication could wrap.
    if (digit > max || v > (max - digit) / 10) failInput(option, text, range);
    v = v * 10 + digit;
  }
  return v;
}

}  // namespace tractor_coop
