#pragma once

#include <linux/can.h>

#include <cstdint>
#include <string>
#include <vector>

namespace tractor_coop {
namespace can {

/// Builds a data frame with a 29-bit (extended) identifier; throws InvalidInput for an id above
/// 29 bits or more than 8 data bytes.
can_frame makeExtendedFrame(std::uint32_t id29, const std::vector<std::uint8_t>& data);

/// Builds a data frame with an 11-bit (standard) identifier; same checks with an 11-bit limit.
can_frame makeStandardFrame(std::uint32_t id11, const std::vector<std::uint8_t>& data);

/// Why a frame cannot go onto a bus, or "" when it can: an extended id above 29 bits, a standard
/// id above 11 bits, a DLC above 8, or an error frame (only the controller emits those).
/// Checked by every driver before sending, like ros_canopen's frame validation.
std::string frameSendProblem(const can_frame& frame);

/// Throws InvalidInput naming `what` when frameSendProblem(frame) is not empty.
void requireSendable(const std::string& what, const can_frame& frame);

/// The frame as candump prints it on one line: "18AD00F0#0102" (extended ids with 8 hex digits,
/// standard ids with 3, "R" for a remote request), the format of can-utils' lib.c.
std::string formatFrame(const can_frame& frame);

/// Parses formatFrame's text back ("123#11223344", "18AD00F0#", "123#R"); throws InvalidInput
/// naming the text on anything malformed.
can_frame parseFrame(const std::string& text);

/// True if `frame` passes the SocketCAN-style receive filter set: it passes when any filter
/// matches, a filter matches when (id & mask) == (filter id & mask), CAN_INV_FILTER in the filter
/// id inverts that filter. Error frames never pass normal filters (the kernel adds CAN_ERR_FLAG to
/// each mask). An empty set passes nothing, as with setsockopt(CAN_RAW_FILTER, 0 filters).
bool passesFilters(const can_frame& frame, const std::vector<can_filter>& filters);

/// The default filter set: one filter {0, 0} that passes every data and remote frame.
std::vector<can_filter> acceptAllFilters();

/// Byte-wise equality of id, DLC and the first DLC data bytes (padding bytes are ignored).
bool sameFrame(const can_frame& a, const can_frame& b);

}  // namespace can
}  // namespace tractor_coop
