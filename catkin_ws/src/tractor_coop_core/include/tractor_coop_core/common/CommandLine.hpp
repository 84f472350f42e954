#pragma once

#include <cstdint>
#include <string>

namespace tractor_coop {

/// Parses a command-line integer strictly: decimal digits only (no sign, no blanks, no trailing
/// characters, no wrap-around), in [0, max]. Throws InvalidInput naming `option` and the text.
std::uint64_t parseUnsignedArg(const std::string& option, const std::string& text, std::uint64_t max);

}  // namespace tractor_coop
