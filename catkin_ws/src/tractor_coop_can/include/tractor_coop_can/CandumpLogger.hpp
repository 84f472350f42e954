#pragma once

#include <linux/can.h>

#include <chrono>
#include <cstdint>
#include <cstdio>
#include <string>

namespace tractor_coop {
namespace can {

/// One line of a candump log: "(1700000000.123456) can0 18AD00F0#0102030405060708" (candump -l
/// format: seconds with 10 digits, microseconds with 6, interface, frame as formatFrame).
std::string formatCandumpLine(std::chrono::system_clock::time_point stamp, const std::string& interface,
                              const can_frame& frame);

/// A parsed candump log line.
struct CandumpRecord {
  std::int64_t seconds = 0;
  std::int32_t microseconds = 0;
  std::string interface;
  can_frame frame{};
};

/// Parses one candump log line; throws InvalidInput naming the line when it is malformed.
CandumpRecord parseCandumpLine(const std::string& line);

/// Writes a candump-format log of a bus, readable by can-utils (log2long, canplayer, log2asc),
/// so a recorded simulation can be inspected and replayed with standard tools.
class CandumpLogger {
 public:
  /// Opens (truncates) `path`; CanDriverError naming it if that fails. `interface` is the name
  /// written on each line (candump allows [A-Za-z0-9_-], at most 15 characters; else InvalidInput).
  CandumpLogger(const std::string& path, std::string interface);
  ~CandumpLogger();
  CandumpLogger(const CandumpLogger&) = delete;
  CandumpLogger& operator=(const CandumpLogger&) = delete;

  /// Appends one line stamped `stamp`.
  void log(const can_frame& frame, std::chrono::system_clock::time_point stamp);
  /// Appends one line stamped now (wall clock, as candump does).
  void log(const can_frame& frame) { log(frame, std::chrono::system_clock::now()); }
  /// Pushes buffered lines to the file (so a reader sees them); CanDriverError on failure.
  void flush();
  /// Lines appended since construction.
  std::size_t linesWritten() const { return lines_; }

 private:
  std::string path_;
  std::string interface_;
  std::FILE* file_ = nullptr;
  std::size_t lines_ = 0;
};

}  // namespace can
}  // namespace tractor_coop
