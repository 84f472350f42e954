#pragma once

#include <stdexcept>
#include <string>
#include <vector>

namespace tractor_coop {

/// The one error type for bad inputs and configuration in the core. The message always names the
/// offending input (parameter name) and its value, so a node can print it as is and exit; an error
/// found while a config file was read also names that file first ("<file>: <name> = ...").
class InvalidInput : public std::invalid_argument {
 public:
  explicit InvalidInput(const std::string& what) : std::invalid_argument(what) {}
  /// The message becomes "<file>: <what>".
  InvalidInput(const std::string& file, const std::string& what) : std::invalid_argument(file + ": " + what), file_(file) {}
  /// For a message that already names `file` (as "config file = <file>: ..."): kept as is.
  struct NamesFile {};
  InvalidInput(NamesFile, const std::string& file, const std::string& what) : std::invalid_argument(what), file_(file) {}
  /// The config file the message names, "" when it names none.
  const std::string& file() const { return file_; }

 private:
  std::string file_;
};

/// Formats a double for error messages (shortest round-trip form, "nan", "inf").
std::string formatValue(double value);

/// Throws InvalidInput("<name> = <value>: <why>").
[[noreturn]] void failInput(const std::string& name, const std::string& value, const std::string& why);

/// Each returns the value unchanged or throws InvalidInput naming `name` and the value.
double requireFinite(const std::string& name, double value);
double requirePositive(const std::string& name, double value);     ///< finite and > 0
double requireNonNegative(const std::string& name, double value);  ///< finite and >= 0
/// Finite and in [lo, hi]; `bound_note` (optional) says where a bound comes from, e.g. "the upper
/// bound is rt1's vehicle.max_speed_kmh". The check is recorded while a RangeRecorder is alive.
double requireInRange(const std::string& name, double value, double lo, double hi, const std::string& bound_note = "");
/// The same for integer parameters (counts, indices, seeds).
long long requireIntInRange(const std::string& name, long long value, long long lo, long long hi);

/// One range check a config reader applied: `name` must lie in [lo, hi]. `file` is the config
/// file being read then (see readConfigFile), "" outside one.
struct CheckedRange {
  std::string file;
  std::string name;
  double lo = 0.0;
  double hi = 0.0;
  bool integer = false;
};

/// While alive, every requireInRange / requireIntInRange on this thread is recorded: the ranges a
/// configuration was actually checked against, for tools that print them (one definition: the
/// checks themselves). Not nestable.
class RangeRecorder {
 public:
  RangeRecorder();
  ~RangeRecorder();
  RangeRecorder(const RangeRecorder&) = delete;
  RangeRecorder& operator=(const RangeRecorder&) = delete;
  /// In check order; a name checked more than once appears once per check.
  const std::vector<CheckedRange>& ranges() const { return ranges_; }
  /// Called by the checks.
  void add(CheckedRange r) { ranges_.push_back(std::move(r)); }

 private:
  std::vector<CheckedRange> ranges_;
};

/// Marks the config file being read on this thread while alive (innermost wins).
class ConfigFileScope {
 public:
  explicit ConfigFileScope(const std::string& file);
  ~ConfigFileScope();
  ConfigFileScope(const ConfigFileScope&) = delete;
  ConfigFileScope& operator=(const ConfigFileScope&) = delete;
  /// The innermost file being read, "" when none.
  static std::string current();
};

/// Runs `read` as the reading of config file `file`: ranges recorded meanwhile carry the file, and
/// an InvalidInput that names no file yet is rethrown naming it ("<file>: <name> = <value>: ...").
template <class Read>
auto readConfigFile(const std::string& file, Read&& read) -> decltype(read()) {
  ConfigFileScope scope(file);
  try {
    return read();
  } catch (const InvalidInput& e) {
    if (!e.file().empty()) throw;
    throw InvalidInput(file, e.what());
  }
}

}  // namespace tractor_coop
