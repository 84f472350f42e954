#include "tractor_coop_core/common/Validate.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

namespace tractor_coop {

std::string formatValue(double value) {
  if (std::isnan(value)) return "nan";
  if (std::isinf(value)) return value > 0 ? "inf" : "-inf";
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.17g", value);
  // Prefer the shortest representation that round-trips.
  for (int prec = 1; prec <= 17; ++prec) {
    char shorter[64];
    std::snprintf(shorter, sizeof(shorter), "%.*g", prec, value);
    // Exponent form only for very small or large magnitudes ("20", not "2e+01").
    const bool plain_range = std::fabs(value) >= 1e-4 && std::fabs(value) < 1e15;
    if (plain_range && std::strchr(shorter, 'e') != nullptr) continue;
    if (std::strtod(shorter, nullptr) == value) return shorter;
  }
  return buf;
}

void failInput(const std::string& name, const std::string& value, const std::string& why) {
  throw InvalidInput(name + " = " + value + ": " + why);
}

double requireFinite(const std::string& name, double value) {
  if (!std::isfinite(value)) failInput(name, formatValue(value), "must be a finite number");
  return value;
}

double requirePositive(const std::string& name, double value) {
  requireFinite(name, value);
  if (!(value > 0.0)) failInput(name, formatValue(value), "must be > 0");
  return value;
}

double requireNonNegative(const std::string& name, double value) {
  requireFinite(name, value);
  if (value < 0.0) failInput(name, formatValue(value), "must be >= 0");
  return value;
}

namespace {

thread_local RangeRecorder* t_recorder = nullptr;
thread_local std::vector<std::string> t_files;

void record(const std::string& name, double lo, double hi, bool integer) {
  if (t_recorder != nullptr) t_recorder->add({ConfigFileScope::current(), name, lo, hi, integer});
}

}  // namespace

double requireInRange(const std::string& name, double value, double lo, double hi, const std::string& bound_note) {
  record(name, lo, hi, false);
  const std::string range = "[" + formatValue(lo) + ", " + formatValue(hi) + "]";
  const std::string note = bound_note.empty() ? "" : " (" + bound_note + ")";
  if (!std::isfinite(value)) failInput(name, formatValue(value), "must be a finite number in " + range + note);
  if (value < lo || value > hi) failInput(name, formatValue(value), "must be in " + range + note);
  return value;
}

long long requireIntInRange(const std::string& name, long long value, long long lo, long long hi) {
  record(name, static_cast<double>(lo), static_cast<double>(hi), true);
  if (value < lo || value > hi) {
    failInput(name, std::to_string(value), "must be an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  }
  return value;
}

RangeRecorder::RangeRecorder() { t_recorder = this; }

RangeRecorder::~RangeRecorder() { t_recorder = nullptr; }

ConfigFileScope::ConfigFileScope(const std::string& file) { t_files.push_back(file); }

ConfigFileScope::~ConfigFileScope() { t_files.pop_back(); }

std::string ConfigFileScope::current() { return t_files.empty() ? std::string() : t_files.back(); }

}  // namespace tractor_coop
