#include "tractor_coop_can/CandumpLogger.hpp"

#include <cerrno>
#include <cstring>

#include "tractor_coop_can/CanDriver.hpp"
#include "tractor_coop_can/CanFrame.hpp"
#include "tractor_coop_core/common/Validate.hpp"

namespace tractor_coop {
namespace can {

namespace {
bool validInterfaceName(const std::string& name) {
  if (name.empty() || name.size() > 15) return false;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' || c == '-';
    if (!ok) return false;
  }
  return true;
}
}  // namespace

std::string formatCandumpLine(std::chrono::system_clock::time_point stamp, const std::string& interface,
                              const can_frame& frame) {
  const auto us = std::chrono::duration_cast<std::chrono::microseconds>(stamp.time_since_epoch()).count();
  // Floor division so times before the epoch would still give 0..999999 microseconds.
  long long sec = us / 1000000;
  long long usec = us % 1000000;
  if (usec < 0) {
    usec += 1000000;
    --sec;
  }
  char head[48];
  std::snprintf(head, sizeof(head), "(%010lld.%06lld) ", sec, usec);
  return std::string(head) + interface + " " + formatFrame(frame);
}

CandumpRecord parseCandumpLine(const std::string& line) {
  const auto bad = [&line](const std::string& why) { failInput("candump line", "'" + line + "'", why); };
  if (line.size() < 4 || line[0] != '(') bad("must start with '(<seconds>.<microseconds>)'");
  const auto close = line.find(')');
  if (close == std::string::npos) bad("missing ')'");
  const std::string stamp = line.substr(1, close - 1);
  const auto dot = stamp.find('.');
  if (dot == std::string::npos || dot == 0 || stamp.size() - dot - 1 != 6) bad("time must be <seconds>.<6 digits>");
  for (std::size_t i = 0; i < stamp.size(); ++i) {
    if (i != dot && (stamp[i] < '0' || stamp[i] > '9')) bad("time is not decimal");
  }
  CandumpRecord r;
  r.seconds = std::stoll(stamp.substr(0, dot));
  r.microseconds = std::stoi(stamp.substr(dot + 1));
  if (close + 1 >= line.size() || line[close + 1] != ' ') bad("expected one space after the time");
  const auto space = line.find(' ', close + 2);
  if (space == std::string::npos) bad("expected '<interface> <frame>' after the time");
  r.interface = line.substr(close + 2, space - close - 2);
  if (!validInterfaceName(r.interface)) bad("invalid interface name");
  r.frame = parseFrame(line.substr(space + 1));
  return r;
}

CandumpLogger::CandumpLogger(const std::string& path, std::string interface)
    : path_(path), interface_(std::move(interface)) {
  if (!validInterfaceName(interface_)) {
    failInput("candump interface name", "'" + interface_ + "'", "must be 1..15 characters of [A-Za-z0-9_-]");
  }
  file_ = std::fopen(path_.c_str(), "w");
  if (!file_) throw CanDriverError("candump log '" + path_ + "': cannot open for writing: " + std::strerror(errno));
}

CandumpLogger::~CandumpLogger() {
  if (file_) std::fclose(file_);
}

void CandumpLogger::log(const can_frame& frame, std::chrono::system_clock::time_point stamp) {
  const std::string line = formatCandumpLine(stamp, interface_, frame) + "\n";
  if (std::fwrite(line.data(), 1, line.size(), file_) != line.size()) {
    throw CanDriverError("candump log '" + path_ + "': write failed: " + std::strerror(errno));
  }
  ++lines_;
}

void CandumpLogger::flush() {
  if (std::fflush(file_) != 0) throw CanDriverError("candump log '" + path_ + "': flush failed: " + std::strerror(errno));
}

}  // namespace can
}  // namespace tractor_coop
