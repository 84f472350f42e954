#include "tractor_coop_link/UdpmWire.hpp"

#include <cstring>
#include <stdexcept>

#include "tractor_coop_core/common/Validate.hpp"

namespace tractor_coop {
namespace {

std::uint32_t readU32(const std::uint8_t* p) {
  return (std::uint32_t{p[0]} << 24) | (std::uint32_t{p[1]} << 16) | (std::uint32_t{p[2]} << 8) |
         std::uint32_t{p[3]};
}

std::uint16_t readU16(const std::uint8_t* p) {
  return static_cast<std::uint16_t>((p[0] << 8) | p[1]);
}

void writeU32(std::uint8_t* p, std::uint32_t v) {
  p[0] = static_cast<std::uint8_t>(v >> 24);
  p[1] = static_cast<std::uint8_t>(v >> 16);
  p[2] = static_cast<std::uint8_t>(v >> 8);
  p[3] = static_cast<std::uint8_t>(v);
}

UdpmParsed dropped(UdpmDrop reason, std::uint32_t seqno = 0) {
  UdpmParsed r;
  r.kind = UdpmParsed::Kind::Dropped;
  r.reason = reason;
  r.seqno = seqno;
  return r;
}

// Length of the NUL-terminated string at data[begin, size), or -1 without a NUL there.
std::int64_t terminatedLength(const std::uint8_t* data, std::size_t begin, std::size_t size) {
  if (begin >= size) return -1;
  const void* nul = std::memchr(data + begin, 0, size - begin);
  if (nul == nullptr) return -1;
  return static_cast<const std::uint8_t*>(nul) - (data + begin);
}

}  // namespace

const char* udpmDropName(UdpmDrop reason) {
  switch (reason) {
    case UdpmDrop::Oversized:
      return "oversized";
    case UdpmDrop::ShortHeader:
      return "short_header";
    case UdpmDrop::BadMagic:
      return "bad_magic";
    case UdpmDrop::BadFragment:
      return "bad_fragment";
    case UdpmDrop::Fragment:
      return "fragment";
    case UdpmDrop::UnterminatedChannel:
      return "unterminated_channel";
    case UdpmDrop::LongChannel:
      return "long_channel";
    case UdpmDrop::UnknownChannel:
      return "unknown_channel";
  }
  return "unknown";
}

std::uint64_t DatagramCounters::droppedTotal() const {
  std::uint64_t n = 0;
  for (const auto d : dropped) n += d;
  return n;
}

UdpmParser::UdpmParser(std::size_t max_payload_bytes) : max_payload_(max_payload_bytes) {}

int UdpmParser::addChannel(const std::string& channel, bool accept) {
  if (channel.empty() || channel.size() > kUdpmMaxChannelBytes ||
      channel.find('\0') != std::string::npos) {
    failInput("LCM channel", "\"" + channel + "\"", "must be 1..63 bytes without NUL (LCM's limit)");
  }
  const int existing = findChannel(channel);
  if (existing >= 0) {
    channels_[existing].accept = channels_[existing].accept || accept;
    return existing;
  }
  channels_.push_back(Channel{channel, accept});
  return static_cast<int>(channels_.size()) - 1;
}

int UdpmParser::findChannel(const std::string& channel) const {
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    if (channels_[i].name == channel) return static_cast<int>(i);
  }
  return -1;
}

UdpmParsed UdpmParser::parse(const std::uint8_t* data, std::size_t size) const {
  if (size > maxDatagramBytes()) return dropped(UdpmDrop::Oversized);
  if (size < kUdpmShortHeaderBytes) return dropped(UdpmDrop::ShortHeader);
  const std::uint32_t magic = readU32(data);
  const std::uint32_t seqno = readU32(data + 4);

  if (magic == kUdpmMagicFragment) {
    // Checked as a reassembler would have to (all sums in 64 bits), then refused either way:
    // a link message never needs more than one datagram.
    if (size < kUdpmFragmentHeaderBytes) return dropped(UdpmDrop::ShortHeader, seqno);
    const std::uint64_t msg_size = readU32(data + 8);
    const std::uint64_t offset = readU32(data + 12);
    const std::uint16_t fragment_no = readU16(data + 16);
    const std::uint16_t fragments = readU16(data + 18);
    if (msg_size == 0 || msg_size > max_payload_) return dropped(UdpmDrop::BadFragment, seqno);
    if (fragments == 0 || fragment_no >= fragments) return dropped(UdpmDrop::BadFragment, seqno);
    std::uint64_t body = size - kUdpmFragmentHeaderBytes;
    if (fragment_no == 0) {
      if (offset != 0) return dropped(UdpmDrop::BadFragment, seqno);
      const std::int64_t len = terminatedLength(data, kUdpmFragmentHeaderBytes, size);
      if (len < 0 || static_cast<std::uint64_t>(len) > kUdpmMaxChannelBytes) {
        return dropped(UdpmDrop::BadFragment, seqno);
      }
      body -= static_cast<std::uint64_t>(len) + 1;
    }
    if (offset + body > msg_size) return dropped(UdpmDrop::BadFragment, seqno);
    return dropped(UdpmDrop::Fragment, seqno);
  }
  if (magic != kUdpmMagicShort) return dropped(UdpmDrop::BadMagic, seqno);

  const std::int64_t len = terminatedLength(data, kUdpmShortHeaderBytes, size);
  if (len < 0) return dropped(UdpmDrop::UnterminatedChannel, seqno);
  const std::size_t channel_len = static_cast<std::size_t>(len);
  if (channel_len > kUdpmMaxChannelBytes) return dropped(UdpmDrop::LongChannel, seqno);
  const char* name = reinterpret_cast<const char*>(data + kUdpmShortHeaderBytes);
  for (std::size_t i = 0; i < channels_.size(); ++i) {
    const Channel& c = channels_[i];
    if (c.name.size() != channel_len || std::memcmp(c.name.data(), name, channel_len) != 0) continue;
    UdpmParsed r;
    r.kind = c.accept ? UdpmParsed::Kind::Accepted : UdpmParsed::Kind::OwnEcho;
    r.channel_index = static_cast<int>(i);
    r.seqno = seqno;
    const std::size_t start = kUdpmShortHeaderBytes + channel_len + 1;  // <= size: the NUL is there
    r.payload = data + start;
    r.payload_size = size - start;
    return r;
  }
  return dropped(UdpmDrop::UnknownChannel, seqno);
}

std::vector<std::uint8_t> encodeUdpmShort(std::uint32_t seqno, const std::string& channel,
                                          const std::uint8_t* payload, std::size_t size) {
  if (channel.empty() || channel.size() > kUdpmMaxChannelBytes ||
      channel.find('\0') != std::string::npos) {
    throw std::length_error("LCM channel \"" + channel + "\" must be 1..63 bytes without NUL");
  }
  std::vector<std::uint8_t> out(kUdpmShortHeaderBytes + channel.size() + 1 + size);
  writeU32(out.data(), kUdpmMagicShort);
  writeU32(out.data() + 4, seqno);
  std::memcpy(out.data() + kUdpmShortHeaderBytes, channel.data(), channel.size());
  out[kUdpmShortHeaderBytes + channel.size()] = 0;
  if (size > 0) std::memcpy(out.data() + kUdpmShortHeaderBytes + channel.size() + 1, payload, size);
  return out;
}

}  // namespace tractor_coop
