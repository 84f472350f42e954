#pragma once

#include <vector>

namespace tractor_coop {

/// A jump between consecutive passes of an order that is narrower than the skip asked for.
struct NarrowJump {
  int position = 0;  ///< index in the order of the pass the jump leaves (jump position -> position + 1)
  int from = 0;      ///< 0-based pass left
  int to = 0;        ///< 0-based pass entered
  int width() const { return to > from ? to - from : from - to; }  ///< passes between the two, >= 1
};

/// The sequence in which passes are worked. Passes are 0-based and counted from the low-y side;
/// the order always starts at pass 0. `narrow_jumps` lists every jump narrower than skip + 1.
struct PassOrder {
  std::vector<int> passes;
  int skip = 0;
  std::vector<NarrowJump> narrow_jumps;
};

/// 0, 1, 2, ..., n - 1: each turn goes to the neighbouring pass.
PassOrder adjacentOrder(int n);

/// Visits each of n passes once, every jump at least skip + 1 passes wide wherever the count
/// allows. Builds on Eq. 16's interleaving with sets of m = 2 skip + 3 (jumps of skip + 2 and
/// skip + 1); the last set absorbs the passes that do not fill a whole set. When n < 2 skip + 3
/// no such order exists from pass 0 and an exhaustive search returns the one with the fewest
/// (then least narrow, then shortest) narrow jumps. skip = 0 is the adjacent order.
PassOrder skipOrder(int n, int skip);

/// Eq. 16 of the paper literally: m n + 1 passes (Eq. 15, m odd >= 5), sets of m, jumps
/// +ceil(m/2) and -floor(m/2). Returned 0-based (the paper numbers from 1; see oneBased).
PassOrder paperSkipOrder(int m, int n);

/// Pass numbers as the paper writes them (1-based).
std::vector<int> oneBased(const std::vector<int>& passes);

/// Recomputes the jumps of `passes` narrower than skip + 1 (used to fill and to check orders).
std::vector<NarrowJump> findNarrowJumps(const std::vector<int>& passes, int skip);

}  // namespace tractor_coop
