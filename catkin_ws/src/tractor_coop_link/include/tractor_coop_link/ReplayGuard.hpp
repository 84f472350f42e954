#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <vector>

namespace tractor_coop {

/// Limits of the replay guard; validate() throws InvalidInput naming the field.
struct ReplayOptions {
  /// Accept a sequence number up to this far below the highest one accepted (once each), for a
  /// network that reorders. 0 (default): strictly increasing, so a delayed stop/resume command
  /// can never overtake a newer one.
  int window = 0;
  int max_candidate_boots = 3;  ///< unproven boot ids remembered per sender (and echoed)
  int max_retired_boots = 16;   ///< superseded boot ids remembered per sender
  void validate() const;
};

/// Decides whether an authentic packet (its tag already verified) is fresh. Per sender it keeps
/// one confirmed boot with the highest sequence number seen, a few candidate boots not yet proven
/// fresh, and the retired boots it has superseded. A boot becomes confirmed only through a packet
/// that proves it was made after our own process started (a heartbeat echoing our boot id), so
/// packets captured before a restart of either side are never accepted.
class ReplayGuard {
 public:
  enum class Verdict { Accept, Replayed, UnprovenBoot };

  explicit ReplayGuard(ReplayOptions options = {});

  /// `proves_fresh`: the packet carries our own current boot id (heartbeat echo).
  Verdict check(const std::string& sender, std::int64_t boot, std::int64_t seq, bool proves_fresh);

  /// Boot ids of `sender` we have heard: the confirmed one first, then candidates, newest first.
  std::vector<std::int64_t> heardBoots(const std::string& sender) const;
  /// The sender's current boot, once proven fresh.
  std::optional<std::int64_t> confirmedBoot(const std::string& sender) const;
  /// Highest accepted sequence number of the confirmed boot (0 if none).
  std::int64_t highestSeq(const std::string& sender) const;

 private:
  struct Confirmed {
    std::int64_t boot = 0;
    std::int64_t highest = 0;
    std::uint64_t seen = 0;  // bit i: highest - i was accepted (only used when window > 0)
  };
  struct SenderState {
    std::optional<Confirmed> confirmed;
    std::deque<std::int64_t> candidates;  // newest first
    std::deque<std::int64_t> retired;     // newest first
  };
  Verdict checkSeq(Confirmed& c, std::int64_t seq) const;

  ReplayOptions options_;
  std::map<std::string, SenderState> senders_;
};

}  // namespace tractor_coop
