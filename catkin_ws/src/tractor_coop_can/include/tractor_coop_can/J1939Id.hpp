#pragma once

#include <cstdint>
#include <optional>

namespace tractor_coop {
namespace can {

/// Null/global destination address of J1939 / ISO 11783-5: a PDU1 frame sent to 0xFF is for all.
constexpr std::uint8_t kGlobalAddress = 0xFF;

/// The fields of a 29-bit J1939 / ISO 11783 identifier:
///   bits 28..26 priority, 25 EDP, 24 DP, 23..16 PDU format (PF), 15..8 PDU specific (PS), 7..0 SA.
/// A PGN is EDP|DP|PF|PS (18 bits). For PF < 240 (PDU1) PS is the destination address and the
/// PGN's low byte is 0; for PF >= 240 (PDU2) PS is the group extension, part of the PGN, and the
/// message goes to everyone (destination reported as kGlobalAddress).
struct J1939Id {
  std::uint8_t priority = 6;  ///< 0 (highest) .. 7
  std::uint32_t pgn = 0;      ///< 18-bit parameter group number, EDP = 0
  std::uint8_t destination = kGlobalAddress;  ///< PDU1 only
  std::uint8_t source = 0xFE;                 ///< source address (0xFE = null address)
};

/// True if `pgn` is a PDU1 (destination specific) group: PDU format byte below 240.
bool isPdu1(std::uint32_t pgn);

/// Packs the fields into a 29-bit identifier (without CAN_EFF_FLAG). Throws InvalidInput for
/// priority > 7, a PGN above 18 bits or with EDP set, a PDU1 PGN with a non-zero low byte, or a
/// PDU2 PGN with a destination other than kGlobalAddress (PDU2 cannot address one node).
std::uint32_t encodeJ1939Id(const J1939Id& id);

/// Splits a 29-bit identifier into its fields; nullopt when EDP is set (EDP=1 is ISO 15765-3 or
/// reserved, not J1939) or the value has bits above 29.
std::optional<J1939Id> decodeJ1939Id(std::uint32_t id29);

}  // namespace can
}  // namespace tractor_coop
