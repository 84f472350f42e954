#include "tractor_coop_core/planning/PassOrder.hpp"

#include <algorithm>
#include <cstdlib>
#include <numeric>
#include <string>
#include <tuple>

#include "tractor_coop_core/common/Validate.hpp"

namespace tractor_coop {
namespace {

// Interleaves [a, a+p) with [a+p, a+count) starting at a: a, a+p, a+1, a+p+1, ...
// Equal halves (count = 2p) end at a+count-1 with jumps +p, -(p-1); count = 2p+1 uses halves
// p+1 and p, jumps +(p+1), -p, and ends in the middle at a+p. Appends all but `a` itself.
void appendInterleaved(int a, int count, std::vector<int>& out) {
  const int p = count / 2 + (count % 2);  // size of the low half
  for (int i = 0; i < p; ++i) {
    if (i > 0) out.push_back(a + i);
    if (a + p + i < a + count) out.push_back(a + p + i);
  }
}

// Exhaustive search for small counts where no order meets the skip everywhere.
std::vector<int> bestSmallOrder(int n, int skip) {
  std::vector<int> rest(n - 1);
  std::iota(rest.begin(), rest.end(), 1);
  std::vector<int> best;
  std::tuple<int, int, int> bestScore{1 << 30, 0, 0};
  do {
    std::vector<int> order{0};
    order.insert(order.end(), rest.begin(), rest.end());
    int narrow = 0, shortfall = 0, travel = 0;
    for (std::size_t i = 1; i < order.size(); ++i) {
      const int w = std::abs(order[i] - order[i - 1]);
      travel += w;
      if (w < skip + 1) {
        ++narrow;
        shortfall += skip + 1 - w;
      }
    }
    const std::tuple<int, int, int> score{narrow, shortfall, travel};
    if (score < bestScore) {
      bestScore = score;
      best = order;
    }
  } while (std::next_permutation(rest.begin(), rest.end()));
  return best;
}

}  // namespace

std::vector<NarrowJump> findNarrowJumps(const std::vector<int>& passes, int skip) {
  std::vector<NarrowJump> out;
  for (std::size_t i = 1; i < passes.size(); ++i) {
    NarrowJump j;
    j.position = static_cast<int>(i - 1);
    j.from = passes[i - 1];
    j.to = passes[i];
    if (j.width() < skip + 1) out.push_back(j);
  }
  return out;
}

PassOrder adjacentOrder(int n) {
  if (n < 1) failInput("pass count", std::to_string(n), "must be >= 1");
  PassOrder o;
  o.passes.resize(n);
  std::iota(o.passes.begin(), o.passes.end(), 0);
  o.skip = 0;
  return o;
}

PassOrder skipOrder(int n, int skip) {
  if (n < 1) failInput("pass count", std::to_string(n), "must be >= 1");
  if (skip < 0) failInput("planner.skip", std::to_string(skip), "must be >= 0");
  if (skip == 0) return adjacentOrder(n);
  PassOrder o;
  o.skip = skip;
  const int m = 2 * skip + 3;  // new passes per set of Eq. 16
  if (n < m) {
    // From pass 0 at least 2 skip + 3 passes are needed to keep every jump wide enough.
    if (n <= 9) {
      o.passes = bestSmallOrder(n, skip);
    } else {
      // Too many to search: one interleaved set, the widest jumps the count allows.
      o.passes.push_back(0);
      appendInterleaved(0, n, o.passes);
    }
    o.narrow_jumps = findNarrowJumps(o.passes, skip);
    return o;
  }
  int sets = (n - 1) / m;
  int last = n - sets * m;  // passes in the final set, counting the pass it starts from
  if (last > 1 && last < m) {
    // Too few to interleave on their own: merge them into the previous set.
    --sets;
    last += m;
  }
  o.passes.push_back(0);
  int a = 0;
  for (int s = 0; s < sets; ++s) {
    appendInterleaved(a, m + 1, o.passes);
    a += m;
  }
  if (last > 1) appendInterleaved(a, last, o.passes);
  o.narrow_jumps = findNarrowJumps(o.passes, skip);
  return o;
}

PassOrder paperSkipOrder(int m, int n) {
  if (m < 5 || m % 2 == 0) failInput("m", std::to_string(m), "Eq. 15 needs m = 2x + 1 with x > 1 (odd, >= 5)");
  if (n < 1) failInput("n", std::to_string(n), "must be >= 1");
  PassOrder o;
  o.skip = m / 2 - 1;  // narrowest jump floor(m/2) skips floor(m/2) - 1 passes
  std::vector<int> a{1};
  for (int set = 0; set < n; ++set) {
    for (int i = 2; i <= m + 1; ++i) {
      // Eq. 16: even i adds ceil(m/2), odd i subtracts floor(m/2).
      a.push_back(i % 2 == 0 ? a.back() + (m + 1) / 2 : a.back() - m / 2);
    }
  }
  for (int v : a) o.passes.push_back(v - 1);
  o.narrow_jumps = findNarrowJumps(o.passes, o.skip);
  return o;
}

std::vector<int> oneBased(const std::vector<int>& passes) {
  std::vector<int> out(passes);
  for (int& v : out) ++v;
  return out;
}

}  // namespace tractor_coop
