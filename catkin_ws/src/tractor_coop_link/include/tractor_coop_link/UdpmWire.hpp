#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <deque>
#include <string>
#include <vector>

namespace tractor_coop {

/// LCM's UDP multicast wire format (lcm-proj/lcm docs/content/udp-multicast-protocol.md,
/// lcm/udpm_util.h): every datagram starts with a big-endian u32 magic and u32 sequence number.
/// LC02 ("short"): the NUL-terminated channel name follows, then the payload. LC03 (fragment):
/// u32 msg_size, u32 fragment_offset, u16 fragment_no, u16 fragments_in_msg, then (fragment 0
/// only) the NUL-terminated channel, then payload bytes.
constexpr std::uint32_t kUdpmMagicShort = 0x4c433032;     ///< "LC02"
constexpr std::uint32_t kUdpmMagicFragment = 0x4c433033;  ///< "LC03"
constexpr std::size_t kUdpmShortHeaderBytes = 8;
constexpr std::size_t kUdpmFragmentHeaderBytes = 20;
constexpr std::size_t kUdpmMaxChannelBytes = 63;  ///< LCM_MAX_CHANNEL_NAME_LENGTH, NUL excluded

/// Why a received datagram was refused before any of its bytes reached the link. Each has its
/// own counter (DatagramCounters) and a `udpm_<name>` value in the link diagnostics.
enum class UdpmDrop : int {
  Oversized = 0,        ///< more bytes than UdpmParser::maxDatagramBytes()
  ShortHeader,          ///< fewer bytes than the header its magic announces (8 or 20)
  BadMagic,             ///< neither LC02 nor LC03
  BadFragment,          ///< LC03 whose fields contradict each other or the caps
  Fragment,             ///< a consistent LC03 fragment: the link never fragments, so refused
  UnterminatedChannel,  ///< LC02 without a NUL after the header
  LongChannel,          ///< LC02 channel longer than 63 bytes
  UnknownChannel,       ///< LC02 on a channel that is not one of ours
};
constexpr int kUdpmDropCount = 8;

/// Short snake_case name ("bad_fragment"), used in diagnostics keys.
const char* udpmDropName(UdpmDrop reason);

/// What the receive path did with datagrams (all since the transport opened). Invariant:
/// received == accepted + own_echo + sum(dropped).
struct DatagramCounters {
  std::uint64_t received = 0;
  std::uint64_t accepted = 0;  ///< handed to a subscriber (the secure link checks it further)
  std::uint64_t own_echo = 0;  ///< our own packets looped back by multicast: ignored, not an attack
  std::array<std::uint64_t, kUdpmDropCount> dropped{};  ///< indexed by UdpmDrop
  std::uint64_t droppedTotal() const;
};

/// The verdict on one datagram. For an accepted one, `payload` points into the parsed bytes.
struct UdpmParsed {
  enum class Kind { Accepted, OwnEcho, Dropped };
  Kind kind = Kind::Dropped;
  UdpmDrop reason = UdpmDrop::BadMagic;  ///< meaningful when Dropped
  int channel_index = -1;                ///< addChannel() index when Accepted or OwnEcho
  std::uint32_t seqno = 0;
  const std::uint8_t* payload = nullptr;
  std::size_t payload_size = 0;
};

/// Parses untrusted udpm datagrams: a pure function of the bytes and the registered channels (no
/// socket, no allocation, no state between datagrams), so tests and the fuzzer drive it directly.
/// Every length is checked against the bytes present, in 64-bit arithmetic, before it is used.
/// Only LC02 datagrams on a registered channel (exact name) are accepted; LC03 fragments are
/// classified (consistent or not) and refused, since every link message fits one datagram.
class UdpmParser {
 public:
  /// `max_payload_bytes`: the largest payload accepted (the link's max_packet_bytes); datagrams
  /// above 8 + 64 + max_payload_bytes are refused unread.
  explicit UdpmParser(std::size_t max_payload_bytes);

  /// Registers a channel: `accept` true delivers it, false marks our own channel (its loopback
  /// is counted as own_echo). Returns its index. Throws InvalidInput naming `channel` unless it
  /// is 1..63 bytes without NUL.
  int addChannel(const std::string& channel, bool accept);
  /// Index of `channel` or -1.
  int findChannel(const std::string& channel) const;
  /// The name of a registered channel; the reference stays valid while the parser lives.
  const std::string& channel(int index) const { return channels_.at(index).name; }
  std::size_t channelCount() const { return channels_.size(); }

  std::size_t maxPayloadBytes() const { return max_payload_; }
  std::size_t maxDatagramBytes() const {
    return kUdpmShortHeaderBytes + kUdpmMaxChannelBytes + 1 + max_payload_;
  }

  UdpmParsed parse(const std::uint8_t* data, std::size_t size) const;

 private:
  struct Channel {
    std::string name;
    bool accept;
  };
  std::size_t max_payload_;
  std::deque<Channel> channels_;  // a deque: references to names stay valid as channels are added
};

/// One LC02 datagram: header (magic, seqno), channel, NUL, payload. Throws std::length_error if
/// the channel is empty, holds a NUL or is longer than 63 bytes.
std::vector<std::uint8_t> encodeUdpmShort(std::uint32_t seqno, const std::string& channel,
                                          const std::uint8_t* payload, std::size_t size);

}  // namespace tractor_coop
