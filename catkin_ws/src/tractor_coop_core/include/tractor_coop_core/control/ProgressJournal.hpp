#pragma once

#include <cstdint>
#include <optional>
#include <string>

#include <Eigen/Core>

#include "tractor_coop_core/planning/Trajectory.hpp"

namespace tractor_coop {

/// How far a tractor got along its route: what a restarted navigator needs to resume on the right
/// pass and position instead of starting the job again.
struct ProgressRecord {
  std::string tractor_id;              ///< "rt1" | "rt2"
  std::uint64_t route_fingerprint = 0;  ///< routeFingerprint() of the route the progress refers to
  std::size_t segment_index = 0;       ///< segment of the route reached
  double arc_length = 0.0;             ///< s reached within that segment, m (TrajectoryPoint::s)
  std::uint64_t sequence = 0;          ///< increases with every record; tells a newer record apart
  bool completed = false;              ///< the route was driven to its end: never resume from this record

  /// Throws InvalidInput naming `name`.<field> for an empty id, a non-finite or negative arc length.
  void validate(const std::string& name) const;
};

/// A 64-bit FNV-1a hash of the route's id, segment kinds, swaths and point coordinates: a journal
/// written for one plan is never resumed on another (a changed field, spacing or order).
std::uint64_t routeFingerprint(const TractorRoute& route);

/// The part of `route` still to drive from a journaled position: segments from `segment_index` on,
/// the first one starting at its last point with s <= arc_length (so the piece the tractor is on
/// stays). Points keep their s; only segment indices shift (by segment_index). InvalidInput naming
/// `name` for a segment index beyond the route or a non-finite arc length.
TractorRoute remainingRoute(const TractorRoute& route, std::size_t segment_index, double arc_length,
                            const std::string& name);

/// Arc length (Segment point s) of `position` projected onto the polyline of points [first, last]
/// of `segment`, clamped to that range: the progress to journal. Restricted to one leg because a
/// reversing turn drives over its own track again.
double progressAlong(const Segment& segment, std::size_t first, std::size_t last, const Eigen::Vector2d& position);

/// Durable progress journal of one tractor: a single small text file replaced atomically on each
/// record (write a temp file, fsync it, rename it over the journal, fsync the directory), so after
/// a SIGKILL or power loss at any instant the file holds either the previous or the new record,
/// never a torn one. A checksum line guards against a file damaged by other means.
class ProgressJournal {
 public:
  /// `path`: the journal file. Its directory must exist (checked by record()/load()).
  explicit ProgressJournal(std::string path);

  /// The last durable record, or nullopt when there is no journal yet (a fresh job). A file that
  /// does not parse or fails its checksum is an InvalidInput naming the file: a navigator must not
  /// guess where it is.
  std::optional<ProgressRecord> load() const;
  /// load(), then checks the record belongs to `tractor_id` and `fingerprint`; a mismatch is an
  /// InvalidInput naming the file (a journal of another tractor or plan: delete it to start over).
  std::optional<ProgressRecord> loadFor(const std::string& tractor_id, std::uint64_t fingerprint) const;
  /// What a starting navigator resumes from: the record when it belongs to `tractor_id`, to this plan
  /// (`fingerprint`) and the job is not completed; nullopt otherwise. A completed job or another
  /// plan's journal is not an error (a new job starts from the beginning; `ignored` says why, for the
  /// log); another tractor's journal is (InvalidInput: two tractors configured with one file).
  std::optional<ProgressRecord> resumeFor(const std::string& tractor_id, std::uint64_t fingerprint,
                                          std::string* ignored = nullptr) const;

  /// Makes `record` durable before returning (InvalidInput naming the file on any I/O error).
  void record(const ProgressRecord& record);
  /// Removes the journal (job finished or deliberately restarted); the removal is made durable too.
  void clear();

  const std::string& path() const { return path_; }

 private:
  std::string path_;
};

}  // namespace tractor_coop
