#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace tractor_coop {
namespace test {

/// One untrusted datagram through the whole receive chain as a node runs it: UdpmParser on the
/// link's channels (checked against referenceClassify: a disagreement aborts), then for accepted
/// datagrams parseEnvelope, verifyTag and the lcm-gen decoders of all three payload types; the
/// raw bytes also go straight to parseEnvelope. Shared by the libFuzzer target and the gtest
/// that replays the checked-in corpus. Returns the parser's outcome ("accepted", a drop name).
std::string udpmFuzzOne(const std::uint8_t* data, std::size_t size);

}  // namespace test
}  // namespace tractor_coop
