#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <functional>

#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_core/planning/PassOrder.hpp"

using namespace tractor_coop;

namespace {

// True if some order from pass 0 visits all n passes with every jump >= skip + 1 (brute force).
bool wideOrderExists(int n, int skip) {
  std::vector<bool> used(n, false);
  std::function<bool(int, int)> dfs = [&](int at, int count) {
    if (count == n) return true;
    for (int next = 0; next < n; ++next) {
      if (used[next] || std::abs(next - at) < skip + 1) continue;
      used[next] = true;
      if (dfs(next, count + 1)) return true;
      used[next] = false;
    }
    return false;
  };
  used[0] = true;
  return dfs(0, 1);
}

}  // namespace

TEST(PassOrder, PaperExampleM5N2IsLiteral) {
  // Section 2.4: "1->4->2->5->3->6->9->7->10->8->11".
  const PassOrder o = paperSkipOrder(5, 2);
  EXPECT_EQ(oneBased(o.passes), (std::vector<int>{1, 4, 2, 5, 3, 6, 9, 7, 10, 8, 11}));
  EXPECT_EQ(o.skip, 1);
  EXPECT_TRUE(o.narrow_jumps.empty());
}

TEST(PassOrder, PaperM7GivesSkipTwo) {
  const PassOrder o = paperSkipOrder(7, 2);
  EXPECT_EQ(oneBased(o.passes), (std::vector<int>{1, 5, 2, 6, 3, 7, 4, 8, 12, 9, 13, 10, 14, 11, 15}));
  EXPECT_EQ(o.skip, 2);
  for (std::size_t i = 1; i < o.passes.size(); ++i) EXPECT_GE(std::abs(o.passes[i] - o.passes[i - 1]), 3);
  EXPECT_TRUE(o.narrow_jumps.empty());
}

TEST(PassOrder, GeneralSkipMatchesPaperWhereEq15Holds) {
  for (int n = 1; n <= 4; ++n) {
    EXPECT_EQ(skipOrder(5 * n + 1, 1).passes, paperSkipOrder(5, n).passes) << "m = 5, n = " << n;
    EXPECT_EQ(skipOrder(7 * n + 1, 2).passes, paperSkipOrder(7, n).passes) << "m = 7, n = " << n;
    EXPECT_EQ(skipOrder(9 * n + 1, 3).passes, paperSkipOrder(9, n).passes) << "m = 9, n = " << n;
  }
}

TEST(PassOrder, AdjacentAndSkipZero) {
  EXPECT_EQ(adjacentOrder(5).passes, (std::vector<int>{0, 1, 2, 3, 4}));
  EXPECT_EQ(skipOrder(5, 0).passes, adjacentOrder(5).passes);
  EXPECT_TRUE(adjacentOrder(5).narrow_jumps.empty());
}

TEST(PassOrder, PropertyEveryPassOnceJumpsWideWhereCountAllows) {
  for (int k = 0; k <= 3; ++k) {
    for (int n = 1; n <= 60; ++n) {
      SCOPED_TRACE("n = " + std::to_string(n) + ", k = " + std::to_string(k));
      const PassOrder o = skipOrder(n, k);
      ASSERT_EQ(static_cast<int>(o.passes.size()), n);
      EXPECT_EQ(o.passes.front(), 0);
      std::vector<int> sorted = o.passes;
      std::sort(sorted.begin(), sorted.end());
      for (int i = 0; i < n; ++i) ASSERT_EQ(sorted[i], i) << "every pass exactly once";
      // The reported narrow jumps are exactly the jumps narrower than k + 1.
      std::vector<int> narrowAt;
      for (int i = 1; i < n; ++i) {
        if (std::abs(o.passes[i] - o.passes[i - 1]) < k + 1) narrowAt.push_back(i - 1);
      }
      ASSERT_EQ(o.narrow_jumps.size(), narrowAt.size());
      for (std::size_t j = 0; j < narrowAt.size(); ++j) {
        EXPECT_EQ(o.narrow_jumps[j].position, narrowAt[j]);
        EXPECT_EQ(o.narrow_jumps[j].from, o.passes[narrowAt[j]]);
        EXPECT_EQ(o.narrow_jumps[j].to, o.passes[narrowAt[j] + 1]);
      }
      if (k == 0 || n >= 2 * k + 3) {
        EXPECT_TRUE(o.narrow_jumps.empty());
        // Turns stay short: no jump wider than one Eq. 16 set.
        for (int i = 1; i < n; ++i) EXPECT_LE(std::abs(o.passes[i] - o.passes[i - 1]), 2 * k + 3);
      } else if (n > 1) {
        // Narrow jumps only where no order from pass 0 could avoid them.
        EXPECT_FALSE(wideOrderExists(n, k));
        EXPECT_FALSE(o.narrow_jumps.empty());
      }
    }
  }
}

TEST(PassOrder, SmallCountsReportTheNarrowJumps) {
  // Four passes cannot all be 2 apart starting from pass 0: one jump is 1 wide.
  const PassOrder o = skipOrder(4, 1);
  ASSERT_EQ(o.narrow_jumps.size(), 1u);
  EXPECT_EQ(o.narrow_jumps[0].width(), 1);
}

TEST(PassOrder, RejectsBadInput) {
  EXPECT_THROW(skipOrder(0, 1), InvalidInput);
  EXPECT_THROW(skipOrder(5, -1), InvalidInput);
  EXPECT_THROW(paperSkipOrder(4, 1), InvalidInput);
  EXPECT_THROW(paperSkipOrder(3, 1), InvalidInput);
  EXPECT_THROW(paperSkipOrder(5, 0), InvalidInput);
}
