#include "tractor_coop_can/CanFrame.hpp"

#include <cstdio>
#include <cstring>

#include "tractor_coop_core/common/Validate.hpp"

namespace tractor_coop {
namespace can {

namespace {

std::string hex(std::uint32_t value, int digits) {
  char buf[16];
  std::snprintf(buf, sizeof(buf), "%0*X", digits, value);
  return buf;
}

can_frame makeFrame(canid_t id, const std::vector<std::uint8_t>& data) {
  if (data.size() > CAN_MAX_DLEN) {
    failInput("frame data length", std::to_string(data.size()), "a classic CAN frame carries at most 8 bytes");
  }
  can_frame f{};
  f.can_id = id;
  f.can_dlc = static_cast<std::uint8_t>(data.size());
  if (!data.empty()) std::memcpy(f.data, data.data(), data.size());  // data() may be null when empty
  return f;
}

int hexDigit(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  return -1;
}

}  // namespace

can_frame makeExtendedFrame(std::uint32_t id29, const std::vector<std::uint8_t>& data) {
  if (id29 > CAN_EFF_MASK) failInput("extended CAN id", "0x" + hex(id29, 8), "must fit in 29 bits");
  return makeFrame(id29 | CAN_EFF_FLAG, data);
}

can_frame makeStandardFrame(std::uint32_t id11, const std::vector<std::uint8_t>& data) {
  if (id11 > CAN_SFF_MASK) failInput("standard CAN id", "0x" + hex(id11, 3), "must fit in 11 bits");
  return makeFrame(id11, data);
}

std::string frameSendProblem(const can_frame& frame) {
  if (frame.can_id & CAN_ERR_FLAG) return "error frames cannot be sent";
  if (frame.can_dlc > CAN_MAX_DLEN) return "DLC " + std::to_string(frame.can_dlc) + " > 8";
  const canid_t id = frame.can_id & ~(CAN_EFF_FLAG | CAN_RTR_FLAG);
  if (frame.can_id & CAN_EFF_FLAG) {
    if (id > CAN_EFF_MASK) return "extended id 0x" + hex(id, 8) + " wider than 29 bits";
  } else if (id > CAN_SFF_MASK) {
    return "standard id 0x" + hex(id, 3) + " wider than 11 bits (set CAN_EFF_FLAG for a 29-bit id)";
  }
  return "";
}

void requireSendable(const std::string& what, const can_frame& frame) {
  const std::string problem = frameSendProblem(frame);
  if (!problem.empty()) failInput(what, formatFrame(frame), problem);
}

std::string formatFrame(const can_frame& frame) {
  std::string out;
  if (frame.can_id & CAN_EFF_FLAG) {
    out = hex(frame.can_id & CAN_EFF_MASK, 8);
  } else if (frame.can_id & CAN_ERR_FLAG) {
    out = hex(frame.can_id & (CAN_ERR_MASK | CAN_ERR_FLAG), 8);
  } else {
    out = hex(frame.can_id & CAN_SFF_MASK, 3);
  }
  out += '#';
  if (frame.can_id & CAN_RTR_FLAG) {
    out += 'R';
    return out;
  }
  const int n = frame.can_dlc > CAN_MAX_DLEN ? CAN_MAX_DLEN : frame.can_dlc;
  for (int i = 0; i < n; ++i) out += hex(frame.data[i], 2);
  return out;
}

can_frame parseFrame(const std::string& text) {
  const auto hash = text.find('#');
  if (hash == std::string::npos) failInput("CAN frame text", "'" + text + "'", "expected <id>#<data>");
  const std::string id_text = text.substr(0, hash);
  if (id_text.size() != 3 && id_text.size() != 8) {
    failInput("CAN frame text", "'" + text + "'", "id must have 3 (11-bit) or 8 (29-bit) hex digits");
  }
  std::uint32_t id = 0;
  for (char c : id_text) {
    const int d = hexDigit(c);
    if (d < 0) failInput("CAN frame text", "'" + text + "'", "id is not hexadecimal");
    id = id * 16 + static_cast<std::uint32_t>(d);
  }
  can_frame f{};
  if (id_text.size() == 8) {
    if (id > CAN_EFF_MASK) failInput("CAN frame text", "'" + text + "'", "29-bit id out of range");
    f.can_id = id | CAN_EFF_FLAG;
  } else {
    if (id > CAN_SFF_MASK) failInput("CAN frame text", "'" + text + "'", "11-bit id out of range");
    f.can_id = id;
  }
  const std::string data = text.substr(hash + 1);
  if (data == "R") {
    f.can_id |= CAN_RTR_FLAG;
    return f;
  }
  if (data.size() % 2 != 0 || data.size() > 2 * CAN_MAX_DLEN) {
    failInput("CAN frame text", "'" + text + "'", "data must be 0..8 bytes of two hex digits each");
  }
  for (std::size_t i = 0; i < data.size(); i += 2) {
    const int hi = hexDigit(data[i]);
    const int lo = hexDigit(data[i + 1]);
    if (hi < 0 || lo < 0) failInput("CAN frame text", "'" + text + "'", "data is not hexadecimal");
    f.data[i / 2] = static_cast<std::uint8_t>(hi * 16 + lo);
  }
  f.can_dlc = static_cast<std::uint8_t>(data.size() / 2);
  return f;
}

bool passesFilters(const can_frame& frame, const std::vector<can_filter>& filters) {
  for (const can_filter& filter : filters) {
    const bool inverted = (filter.can_id & CAN_INV_FILTER) != 0;
    const canid_t filter_id = filter.can_id & ~CAN_INV_FILTER;
    // As af_can.c: error frames are kept apart from data frames by adding CAN_ERR_FLAG to the mask.
    const canid_t mask = filter.can_mask | CAN_ERR_FLAG;
    const bool match = (frame.can_id & mask) == (filter_id & mask);
    if (match != inverted) return true;
  }
  return false;
}

std::vector<can_filter> acceptAllFilters() { return {can_filter{0, 0}}; }

bool sameFrame(const can_frame& a, const can_frame& b) {
  if (a.can_id != b.can_id || a.can_dlc != b.can_dlc) return false;
  const int n = a.can_dlc > CAN_MAX_DLEN ? CAN_MAX_DLEN : a.can_dlc;
  return std::memcmp(a.data, b.data, static_cast<std::size_t>(n)) == 0;
}

}  // namespace can
}  // namespace tractor_coop
