#pragma once

// An independent, deliberately plain restatement of the udpm receive rules of docs/link.md, used
// to check UdpmParser (gtest and fuzzer): it works on a std::string copy, reads fields byte by
// byte into 64-bit integers and searches with std::string::find, sharing no code with the parser.
#include <cstdint>
#include <string>
#include <vector>

namespace tractor_coop {
namespace test {

struct ReferenceVerdict {
  std::string outcome;  ///< "accepted", "own_echo" or a udpmDropName()
  std::size_t payload_offset = 0, payload_size = 0;  ///< for accepted / own_echo
  bool operator==(const ReferenceVerdict& o) const {
    return outcome == o.outcome && payload_offset == o.payload_offset && payload_size == o.payload_size;
  }
};

inline std::uint64_t refField(const std::string& d, std::size_t at, int bytes) {
  std::uint64_t v = 0;
  for (int i = 0; i < bytes; ++i) v = v * 256 + static_cast<unsigned char>(d[at + i]);
  return v;
}

/// `accepted` are delivered channels, `own` our own (their loopback is own_echo).
inline ReferenceVerdict referenceClassify(const std::string& d, std::uint64_t max_payload,
                                          const std::vector<std::string>& accepted,
                                          const std::vector<std::string>& own) {
  const std::uint64_t max_datagram = 8 + 64 + max_payload;
  if (d.size() > max_datagram) return {"oversized"};
  if (d.size() < 8) return {"short_header"};
  const std::uint64_t magic = refField(d, 0, 4);
  if (magic == 0x4c433033) {
    if (d.size() < 20) return {"short_header"};
    const std::uint64_t msg_size = refField(d, 8, 4), offset = refField(d, 12, 4);
    const std::uint64_t no = refField(d, 16, 2), count = refField(d, 18, 2);
    if (msg_size < 1 || msg_size > max_payload) return {"bad_fragment"};
    if (count < 1 || no + 1 > count) return {"bad_fragment"};
    std::uint64_t data_bytes = d.size() - 20;
    if (no == 0) {
      if (offset != 0) return {"bad_fragment"};
      const std::size_t nul = d.find('\0', 20);
      if (nul == std::string::npos || nul - 20 > 63) return {"bad_fragment"};
      data_bytes = d.size() - (nul + 1);
    }
    if (offset + data_bytes > msg_size) return {"bad_fragment"};
    return {"fragment"};
  }
  if (magic != 0x4c433032) return {"bad_magic"};
  const std::size_t nul = d.find('\0', 8);
  if (nul == std::string::npos) return {"unterminated_channel"};
  if (nul - 8 > 63) return {"long_channel"};
  const std::string name = d.substr(8, nul - 8);
  for (const auto& c : accepted)
    if (c == name) return {"accepted", nul + 1, d.size() - (nul + 1)};
  for (const auto& c : own)
    if (c == name) return {"own_echo", nul + 1, d.size() - (nul + 1)};
  return {"unknown_channel"};
}

}  // namespace test
}  // namespace tractor_coop
