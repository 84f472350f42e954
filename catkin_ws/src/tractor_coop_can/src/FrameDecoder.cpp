#include "tractor_coop_can/FrameDecoder.hpp"

#include <cstdio>
#include <cstring>

#include "tractor_coop_can/CanFrame.hpp"

namespace tractor_coop {
namespace can {

namespace {

std::string hex2(std::uint32_t v) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "0x%02X", v);
  return buf;
}

DecodeResult reject(RejectReason reason, std::string detail) {
  DecodeResult r;
  r.reason = reason;
  r.detail = std::move(detail);
  return r;
}

}  // namespace

const char* rejectReasonName(RejectReason reason) {
  switch (reason) {
    case RejectReason::kBadId: return "bad_id";
    case RejectReason::kUnknownPgn: return "unknown_pgn";
    case RejectReason::kBadDlc: return "bad_dlc";
    case RejectReason::kOutOfRange: return "out_of_range";
    case RejectReason::kNotAddressedToUs: return "not_addressed_to_us";
    case RejectReason::kUnexpectedSource: return "unexpected_source";
  }
  return "unknown";
}

std::vector<std::pair<std::string, std::uint64_t>> DecodeCounters::diagnosticRows() const {
  std::vector<std::pair<std::string, std::uint64_t>> rows{{"frames accepted", accepted}, {"frames rejected", totalRejected()}};
  for (std::size_t i = 0; i < kRejectReasonCount; ++i) {
    rows.emplace_back(std::string("frames rejected ") + rejectReasonName(static_cast<RejectReason>(i)), rejected[i]);
  }
  return rows;
}

std::uint64_t DecodeCounters::totalRejected() const {
  std::uint64_t sum = 0;
  for (auto c : rejected) sum += c;
  return sum;
}

DecodeResult decodeFrame(const can_frame& frame, const DecoderOptions& options) {
  const std::string text = formatFrame(frame);
  if (frame.can_id & CAN_ERR_FLAG) return reject(RejectReason::kBadId, "error frame " + text);
  if (frame.can_id & CAN_RTR_FLAG) return reject(RejectReason::kBadId, "remote request " + text);
  if (!(frame.can_id & CAN_EFF_FLAG)) return reject(RejectReason::kBadId, "11-bit id in " + text + " (ISO 11783 uses 29-bit ids)");
  const auto id = decodeJ1939Id(frame.can_id & CAN_EFF_MASK);
  if (!id) return reject(RejectReason::kBadId, "EDP bit set in " + text);

  const std::uint32_t pgn = id->pgn;
  const std::optional<std::uint8_t> length = pgnLength(pgn);  // nullopt: no registered type carries it
  if (!length) return reject(RejectReason::kUnknownPgn, pgnName(pgn) + " in " + text);
  if (frame.can_dlc != *length) {
    return reject(RejectReason::kBadDlc, pgnName(pgn) + " with DLC " + std::to_string(frame.can_dlc) + " (must be " +
                                             std::to_string(*length) + ") in " + text);
  }
  if (isPdu1(pgn) && options.own_address != kGlobalAddress && id->destination != kGlobalAddress &&
      id->destination != options.own_address) {
    return reject(RejectReason::kNotAddressedToUs, pgnName(pgn) + " for " + hex2(id->destination) + " in " + text);
  }
  if (!options.accepted_sources.empty() && options.accepted_sources.count(id->source) == 0 &&
      options.any_source_pgns.count(pgn) == 0) {
    return reject(RejectReason::kUnexpectedSource, pgnName(pgn) + " from " + hex2(id->source) + " in " + text);
  }

  Payload p;
  p.fill(0xFF);
  std::memcpy(p.data(), frame.data, *length);
  std::string problem;
  std::optional<IsoMessage> message = decodePayload(pgn, p, &problem);
  if (!message) return reject(RejectReason::kOutOfRange, pgnName(pgn) + ": " + problem + " in " + text);
  DecodeResult r;
  r.frame = DecodedFrame{*id, std::move(*message)};
  return r;
}

DecodeResult FrameDecoder::decode(const can_frame& frame) {
  DecodeResult r = decodeFrame(frame, options_);
  if (r.ok()) {
    ++counters_.accepted;
  } else {
    ++counters_.rejected[static_cast<std::size_t>(r.reason)];
  }
  return r;
}

}  // namespace can
}  // namespace tractor_coop
