// libFuzzer entry: one input = one datagram off the radio (scripts/fuzz).
#include <cstddef>
#include <cstdint>

#include "UdpmFuzzBody.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  tractor_coop::test::udpmFuzzOne(data, size);
  return 0;
}
