#include "tractor_coop_link/ReplayGuard.hpp"

#include <algorithm>

#include "tractor_coop_core/common/Validate.hpp"

namespace tractor_coop {

void ReplayOptions::validate() const {
  requireInRange("replay.window", window, 0, 63);
  requireInRange("replay.max_candidate_boots", max_candidate_boots, 1, 16);
  requireInRange("replay.max_retired_boots", max_retired_boots, 1, 1024);
}

ReplayGuard::ReplayGuard(ReplayOptions options) : options_(options) { options_.validate(); }

ReplayGuard::Verdict ReplayGuard::checkSeq(Confirmed& c, std::int64_t seq) const {
  if (seq > c.highest) {
    const std::int64_t shift = seq - c.highest;
    c.seen = shift >= 64 ? 1u : ((c.seen << shift) | 1u);
    c.highest = seq;
    return Verdict::Accept;
  }
  const std::int64_t behind = c.highest - seq;
  if (behind > options_.window) return Verdict::Replayed;
  const std::uint64_t bit = std::uint64_t{1} << behind;
  if ((c.seen & bit) != 0) return Verdict::Replayed;
  c.seen |= bit;
  return Verdict::Accept;
}

ReplayGuard::Verdict ReplayGuard::check(const std::string& sender, std::int64_t boot,
                                        std::int64_t seq, bool proves_fresh) {
  SenderState& st = senders_[sender];
  if (std::find(st.retired.begin(), st.retired.end(), boot) != st.retired.end()) {
    return Verdict::Replayed;  // that process of the sender has been superseded
  }
  if (st.confirmed && st.confirmed->boot == boot) return checkSeq(*st.confirmed, seq);

  auto cand = std::find(st.candidates.begin(), st.candidates.end(), boot);
  if (cand != st.candidates.end()) st.candidates.erase(cand);
  if (!proves_fresh) {
    // Authentic but maybe captured earlier: remember it so our heartbeats echo it, and wait for
    // the sender to prove it is alive now.
    st.candidates.push_front(boot);
    while (static_cast<int>(st.candidates.size()) > options_.max_candidate_boots) {
      st.candidates.pop_back();
    }
    return Verdict::UnprovenBoot;
  }
  // A fresh boot of this sender: the previous one is dead, its packets are replays from now on.
  if (st.confirmed) {
    st.retired.push_front(st.confirmed->boot);
    while (static_cast<int>(st.retired.size()) > options_.max_retired_boots) st.retired.pop_back();
  }
  st.confirmed = Confirmed{boot, seq, 1u};
  return Verdict::Accept;
}

std::vector<std::int64_t> ReplayGuard::heardBoots(const std::string& sender) const {
  std::vector<std::int64_t> out;
  auto it = senders_.find(sender);
  if (it == senders_.end()) return out;
  if (it->second.confirmed) out.push_back(it->second.confirmed->boot);
  for (std::int64_t b : it->second.candidates) out.push_back(b);
  return out;
}

std::optional<std::int64_t> ReplayGuard::confirmedBoot(const std::string& sender) const {
  auto it = senders_.find(sender);
  if (it == senders_.end() || !it->second.confirmed) return std::nullopt;
  return it->second.confirmed->boot;
}

std::int64_t ReplayGuard::highestSeq(const std::string& sender) const {
  auto it = senders_.find(sender);
  if (it == senders_.end() || !it->second.confirmed) return 0;
  return it->second.confirmed->highest;
}

}  // namespace tractor_coop
