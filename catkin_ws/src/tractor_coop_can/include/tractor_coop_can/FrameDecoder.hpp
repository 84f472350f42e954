#pragma once

#include <linux/can.h>

#include <array>
#include <cstdint>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "tractor_coop_can/IsoMessages.hpp"
#include "tractor_coop_can/J1939Id.hpp"

namespace tractor_coop {
namespace can {

/// Why a received frame was not turned into a message. Rejected frames are counted and never
/// handed on, so nothing malformed can reach the steering or the speed control.
enum class RejectReason : std::uint8_t {
  kBadId = 0,           ///< 11-bit, remote, error frame, or EDP set
  kUnknownPgn,          ///< a PGN no message type of the IsoMessage registry carries
  kBadDlc,              ///< not 8 data bytes
  kOutOfRange,          ///< a field outside its valid range or a reserved code
  kNotAddressedToUs,    ///< PDU1 frame for another destination address
  kUnexpectedSource,    ///< a source address not in the accepted set
};
constexpr std::size_t kRejectReasonCount = 6;

/// Short name of a reason ("bad_dlc"), used in logs and diagnostics.
const char* rejectReasonName(RejectReason reason);

/// Counts of decoded and rejected frames, by reason.
struct DecodeCounters {
  std::uint64_t accepted = 0;
  std::array<std::uint64_t, kRejectReasonCount> rejected{};
  /// Frames rejected for `r`.
  std::uint64_t count(RejectReason r) const { return rejected[static_cast<std::size_t>(r)]; }
  /// Frames rejected for any reason.
  std::uint64_t totalRejected() const;
  /// The counts as (name, value) rows for a diagnostics status: "frames accepted", "frames
  /// rejected", then "frames rejected <reason>" for every reason (e.g. "frames rejected unknown_pgn").
  std::vector<std::pair<std::string, std::uint64_t>> diagnosticRows() const;
};

/// Which frames a receiver accepts.
struct DecoderOptions {
  /// Own address: PDU1 frames for another destination are rejected (kGlobalAddress = accept any).
  std::uint8_t own_address = kGlobalAddress;
  /// Accepted source addresses; empty = any (a receiver of commands should name its commander).
  std::set<std::uint8_t> accepted_sources;
  /// PGNs accepted from any source despite accepted_sources: the stop switch message (PGN 0xFD02),
  /// which any control function with a stop switch may send (a physical e-stop ECU on the bus).
  std::set<std::uint32_t> any_source_pgns;
};

/// A successfully decoded frame: who sent it to whom, and the message.
struct DecodedFrame {
  J1939Id id;
  IsoMessage message;
};

/// Outcome of decoding one frame: a message, or the reason and a detail sentence.
struct DecodeResult {
  std::optional<DecodedFrame> frame;
  RejectReason reason = RejectReason::kBadId;  ///< meaningful only without `frame`
  std::string detail;                           ///< why, naming the field and raw value
  bool ok() const { return frame.has_value(); }
};

/// Decodes one frame without counting (pure function of the frame and the options).
DecodeResult decodeFrame(const can_frame& frame, const DecoderOptions& options);

/// Decodes frames from a bus and counts the outcomes. Not thread-safe: one per receive loop.
class FrameDecoder {
 public:
  explicit FrameDecoder(DecoderOptions options = {}) : options_(std::move(options)) {}

  /// Decodes and counts; the caller applies result.frame only when ok().
  DecodeResult decode(const can_frame& frame);

  /// Outcomes so far, for diagnostics.
  const DecodeCounters& counters() const { return counters_; }
  const DecoderOptions& options() const { return options_; }  ///< as constructed

 private:
  DecoderOptions options_;
  DecodeCounters counters_;
};

}  // namespace can
}  // namespace tractor_coop
