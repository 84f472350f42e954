#include "tractor_coop_core/control/ProgressJournal.hpp"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <limits>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <sstream>

#include "tractor_coop_core/common/Validate.hpp"

namespace tractor_coop {

namespace {

constexpr const char* kMagic = "tractor_coop_progress 1";
constexpr std::uint64_t kFnvOffset = 14695981039346656037ULL;
constexpr std::uint64_t kFnvPrime = 1099511628211ULL;

std::uint64_t fnv1a(std::uint64_t h, const void* data, std::size_t n) {
  const auto* p = static_cast<const unsigned char*>(data);
  for (std::size_t i = 0; i < n; ++i) {
    h ^= p[i];
    h *= kFnvPrime;
  }
  return h;
}

std::uint64_t fnv1a(const std::string& text) { return fnv1a(kFnvOffset, text.data(), text.size()); }

std::string directoryOf(const std::string& path) {
  const auto slash = path.find_last_of('/');
  if (slash == std::string::npos) return ".";
  if (slash == 0) return "/";
  return path.substr(0, slash);
}

[[noreturn]] void failIo(const std::string& path, const std::string& what) {
  failInput("progress journal " + path, "<io>", what + ": " + std::strerror(errno));
}

void fsyncPath(const std::string& path, int flags, const std::string& journal) {
  const int fd = ::open(path.c_str(), flags | O_CLOEXEC);
  if (fd < 0) failIo(journal, "cannot open " + path + " to fsync");
  const int rc = ::fsync(fd);
  const int saved = errno;
  ::close(fd);
  errno = saved;
  if (rc != 0) failIo(journal, "fsync of " + path + " failed");
}

// The record body (everything the checksum covers), one key per line.
std::string body(const ProgressRecord& r) {
  char s[64];
  std::snprintf(s, sizeof(s), "%.17g", r.arc_length);  // round-trips exactly
  std::ostringstream out;
  out << kMagic << '\n'
      << "tractor_id " << r.tractor_id << '\n'
      << "route_fingerprint " << r.route_fingerprint << '\n'
      << "segment_index " << r.segment_index << '\n'
      << "arc_length " << s << '\n'
      << "sequence " << r.sequence << '\n'
      << "completed " << (r.completed ? 1 : 0) << '\n';
  return out.str();
}

}  // namespace

void ProgressRecord::validate(const std::string& name) const {
  if (tractor_id.empty() || tractor_id.find_first_of(" \n\t") != std::string::npos)
    failInput(name + ".tractor_id", "'" + tractor_id + "'", "must be a non-empty word");
  requireNonNegative(name + ".arc_length", arc_length);
}

std::uint64_t routeFingerprint(const TractorRoute& route) {
  std::uint64_t h = fnv1a(route.tractor_id);
  const auto mix = [&h](const auto& v) { h = fnv1a(h, &v, sizeof(v)); };
  mix(route.segments.size());
  for (const Segment& seg : route.segments) {
    const int kind = seg.kind == Segment::Kind::Pass ? 0 : 1;
    mix(kind);
    mix(seg.swath);
    mix(seg.next_swath);
    mix(seg.points.size());
    for (const TrajectoryPoint& p : seg.points) {
      mix(p.x);
      mix(p.y);
      mix(p.yaw);
      mix(p.s);
    }
  }
  return h;
}

TractorRoute remainingRoute(const TractorRoute& route, std::size_t segment_index, double arc_length,
                            const std::string& name) {
  if (segment_index >= route.segments.size())
    failInput(name + ".segment_index", std::to_string(segment_index),
              "is beyond the route of " + route.tractor_id + " (" + std::to_string(route.segments.size()) + " segments)");
  requireFinite(name + ".arc_length", arc_length);
  TractorRoute rest;
  rest.tractor_id = route.tractor_id;
  rest.segments.assign(route.segments.begin() + static_cast<std::ptrdiff_t>(segment_index), route.segments.end());
  auto& points = rest.segments.front().points;
  std::size_t keep = 0;  // last point with s <= arc_length: the piece the tractor is on
  while (keep + 1 < points.size() && points[keep + 1].s <= arc_length) ++keep;
  // A single point is no polyline: keep the piece to the segment's last point at least.
  if (keep + 1 >= points.size() && points.size() >= 2) keep = points.size() - 2;
  points.erase(points.begin(), points.begin() + static_cast<std::ptrdiff_t>(keep));
  return rest;
}

double progressAlong(const Segment& segment, std::size_t first, std::size_t last, const Eigen::Vector2d& position) {
  const auto& pts = segment.points;
  if (pts.empty()) return 0.0;
  last = std::min(last, pts.size() - 1);
  first = std::min(first, last);
  double best_d2 = std::numeric_limits<double>::infinity();
  double best_s = pts[first].s;
  for (std::size_t i = first; i < last; ++i) {
    const Eigen::Vector2d a(pts[i].x, pts[i].y);
    const Eigen::Vector2d b(pts[i + 1].x, pts[i + 1].y);
    const Eigen::Vector2d ab = b - a;
    const double len2 = ab.squaredNorm();
    const double t = len2 > 0.0 ? std::clamp((position - a).dot(ab) / len2, 0.0, 1.0) : 0.0;
    const double d2 = (a + t * ab - position).squaredNorm();
    if (d2 < best_d2) {
      best_d2 = d2;
      best_s = pts[i].s + t * (pts[i + 1].s - pts[i].s);
    }
  }
  return first == last ? pts[first].s : best_s;
}

ProgressJournal::ProgressJournal(std::string path) : path_(std::move(path)) {
  if (path_.empty()) failInput("progress journal", "''", "needs a file name");
}

std::optional<ProgressRecord> ProgressJournal::load() const {
  struct stat st {};
  if (::stat(path_.c_str(), &st) != 0) {
    if (errno == ENOENT) return std::nullopt;  // no journal: a fresh job
    failIo(path_, "cannot stat");
  }
  std::ifstream in(path_, std::ios::binary);
  if (!in) failIo(path_, "cannot read");
  std::stringstream buffer;
  buffer << in.rdbuf();
  const std::string text = buffer.str();
  const auto fail = [this](const std::string& why) -> void {
    failInput("progress journal " + path_, "<file>", why + " (delete it to start the job from the beginning)");
  };
  const auto checksum_at = text.rfind("checksum ");
  if (checksum_at == std::string::npos) fail("has no checksum line (damaged)");
  const std::string covered = text.substr(0, checksum_at);
  std::uint64_t stored = 0;
  if (std::sscanf(text.c_str() + checksum_at, "checksum %" SCNx64, &stored) != 1) fail("unreadable checksum");
  if (stored != fnv1a(covered)) fail("checksum mismatch (damaged)");

  std::istringstream lines(covered);
  std::string line;
  if (!std::getline(lines, line) || line != kMagic) fail("is not a tractor_coop progress journal");
  ProgressRecord r;
  bool have[5] = {false, false, false, false, false};
  while (std::getline(lines, line)) {
    std::istringstream kv(line);
    std::string key;
    kv >> key;
    if (key == "tractor_id") {
      kv >> r.tractor_id;
      have[0] = true;
    } else if (key == "route_fingerprint") {
      have[1] = static_cast<bool>(kv >> r.route_fingerprint);
    } else if (key == "segment_index") {
      have[2] = static_cast<bool>(kv >> r.segment_index);
    } else if (key == "arc_length") {
      std::string v;
      kv >> v;
      char* end = nullptr;
      r.arc_length = std::strtod(v.c_str(), &end);
      have[3] = !v.empty() && end != nullptr && *end == '\0';
    } else if (key == "sequence") {
      have[4] = static_cast<bool>(kv >> r.sequence);
    } else if (key == "completed") {  // optional: journals written before it existed are not completed
      int c = -1;
      kv >> c;
      if (c != 0 && c != 1) fail("completed must be 0 or 1");
      r.completed = c == 1;
    } else {
      fail("unknown key '" + key + "'");
    }
  }
  for (bool h : have) {
    if (!h) fail("misses a field");
  }
  r.validate("progress journal " + path_);
  return r;
}

std::optional<ProgressRecord> ProgressJournal::loadFor(const std::string& tractor_id, std::uint64_t fingerprint) const {
  auto r = load();
  if (!r) return r;
  if (r->tractor_id != tractor_id)
    failInput("progress journal " + path_ + ": tractor_id", r->tractor_id,
              "belongs to another tractor than " + tractor_id + " (delete it to start over)");
  if (r->route_fingerprint != fingerprint)
    failInput("progress journal " + path_ + ": route_fingerprint", std::to_string(r->route_fingerprint),
              "was written for another plan than this one (" + std::to_string(fingerprint) +
                  "); delete it to start the job from the beginning");
  return r;
}

std::optional<ProgressRecord> ProgressJournal::resumeFor(const std::string& tractor_id, std::uint64_t fingerprint,
                                                         std::string* ignored) const {
  auto r = load();
  if (!r) return r;
  if (r->tractor_id != tractor_id) return loadFor(tractor_id, fingerprint);  // throws, naming tractor_id
  std::string why;
  if (r->route_fingerprint != fingerprint) {
    why = "progress journal " + path_ + " was written for another plan (route_fingerprint " +
          std::to_string(r->route_fingerprint) + ", this plan " + std::to_string(fingerprint) +
          "): not resumed, the job starts from the beginning";
  } else if (r->completed) {
    why = "progress journal " + path_ + " records a completed job (sequence " + std::to_string(r->sequence) +
          "): not resumed, the job starts from the beginning";
  } else {
    return r;
  }
  if (ignored) *ignored = why;
  return std::nullopt;
}

void ProgressJournal::record(const ProgressRecord& record) {
  record.validate("progress record");
  std::string text = body(record);
  char sum[40];
  std::snprintf(sum, sizeof(sum), "checksum %016" PRIx64 "\n", fnv1a(text));
  text += sum;

  const std::string temp = path_ + ".tmp";
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) failIo(path_, "cannot create " + temp);
  std::size_t done = 0;
  while (done < text.size()) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int saved = errno;
      ::close(fd);
      errno = saved;
      failIo(path_, "write to " + temp + " failed");
    }
    done += static_cast<std::size_t>(n);
  }
  // The data must be on disk before the rename makes it the journal, else a crash could leave an
  // empty journal behind the new name.
  if (::fsync(fd) != 0) {
    const int saved = errno;
    ::close(fd);
    errno = saved;
    failIo(path_, "fsync of " + temp + " failed");
  }
  if (::close(fd) != 0) failIo(path_, "close of " + temp + " failed");
  if (::rename(temp.c_str(), path_.c_str()) != 0) failIo(path_, "rename of " + temp + " failed");
  // The rename itself is durable only once the directory entry is.
  fsyncPath(directoryOf(path_), O_RDONLY | O_DIRECTORY, path_);
}

void ProgressJournal::clear() {
  if (::unlink(path_.c_str()) != 0 && errno != ENOENT) failIo(path_, "cannot remove");
  ::unlink((path_ + ".tmp").c_str());
  fsyncPath(directoryOf(path_), O_RDONLY | O_DIRECTORY, path_);
}

}  // namespace tractor_coop
