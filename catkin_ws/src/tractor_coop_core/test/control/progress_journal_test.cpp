#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <string>

#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_core/control/ProgressJournal.hpp"

namespace tractor_coop {
namespace {

// A fresh directory per test, removed afterwards.
class ProgressJournalTest : public ::testing::Test {
 protected:
  void SetUp() override {
    char tmpl[] = "/tmp/progress_journal_test.XXXXXX";
    ASSERT_NE(::mkdtemp(tmpl), nullptr);
    dir_ = tmpl;
    file_ = dir_ + "/rt1.journal";
  }
  void TearDown() override { std::system(("rm -rf '" + dir_ + "'").c_str()); }

  std::string readAll(const std::string& path) const {
    std::ifstream in(path, std::ios::binary);
    return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  }
  void writeAll(const std::string& path, const std::string& text) const {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out << text;
  }

  std::string dir_;
  std::string file_;
};

ProgressRecord sample(std::uint64_t seq) {
  ProgressRecord r;
  r.tractor_id = "rt1";
  r.route_fingerprint = 0xfeedbeefcafe1234ULL;
  r.segment_index = seq / 10;
  r.arc_length = 0.1 * static_cast<double>(seq % 10) + 1.0 / 3.0;  // not a short decimal: exact round trip needed
  r.sequence = seq;
  return r;
}

TractorRoute twoSegmentRoute() {
  TractorRoute route;
  route.tractor_id = "rt1";
  Segment pass;
  pass.kind = Segment::Kind::Pass;
  pass.swath = 0;
  for (int i = 0; i <= 10; ++i) {
    TrajectoryPoint p;
    p.x = i;
    p.s = i;
    pass.points.push_back(p);
  }
  route.segments.push_back(pass);
  Segment turn = pass;
  turn.kind = Segment::Kind::Turn;
  turn.next_swath = 1;
  route.segments.push_back(turn);
  return route;
}

TEST_F(ProgressJournalTest, NoFileMeansFreshJob) {
  ProgressJournal journal(file_);
  EXPECT_FALSE(journal.load().has_value());
  EXPECT_FALSE(journal.loadFor("rt1", 1).has_value());
}

TEST_F(ProgressJournalTest, RecordThenLoadRoundTripsExactly) {
  ProgressJournal journal(file_);
  const ProgressRecord written = sample(37);
  journal.record(written);
  const auto read = ProgressJournal(file_).load();  // a new instance: nothing cached in memory
  ASSERT_TRUE(read.has_value());
  EXPECT_EQ(read->tractor_id, "rt1");
  EXPECT_EQ(read->route_fingerprint, written.route_fingerprint);
  EXPECT_EQ(read->segment_index, 3u);
  EXPECT_EQ(read->arc_length, written.arc_length);  // bit-exact, not approximately
  EXPECT_EQ(read->sequence, 37u);
}

TEST_F(ProgressJournalTest, LaterRecordReplacesEarlierAndLeavesNoTempFile) {
  ProgressJournal journal(file_);
  journal.record(sample(1));
  journal.record(sample(25));
  EXPECT_EQ(journal.load()->sequence, 25u);
  EXPECT_EQ(journal.load()->segment_index, 2u);
  EXPECT_NE(::access((file_ + ".tmp").c_str(), F_OK), 0);
}

TEST_F(ProgressJournalTest, StaleTempFileOfAKilledWriterIsIgnored) {
  ProgressJournal journal(file_);
  journal.record(sample(12));
  writeAll(file_ + ".tmp", "tractor_coop_progress 1\ntractor_id rt1\nsegm");  // torn: killed mid-write
  EXPECT_EQ(journal.load()->sequence, 12u);
  journal.record(sample(13));  // and the next record simply replaces it
  EXPECT_EQ(journal.load()->sequence, 13u);
}

TEST_F(ProgressJournalTest, DamagedFileIsAnErrorNamingIt) {
  ProgressJournal journal(file_);
  journal.record(sample(44));
  std::string text = readAll(file_);
  const auto at = text.find("segment_index 4");
  ASSERT_NE(at, std::string::npos);
  text[at + 14] = '9';  // a flipped digit: the checksum must catch it
  writeAll(file_, text);
  try {
    journal.load();
    FAIL() << "a damaged journal loaded";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find(file_), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("checksum"), std::string::npos) << e.what();
  }
  writeAll(file_, "");
  EXPECT_THROW(journal.load(), InvalidInput);
  writeAll(file_, "something else\n");
  EXPECT_THROW(journal.load(), InvalidInput);
}

TEST_F(ProgressJournalTest, LoadForRejectsAnotherTractorOrPlan) {
  ProgressJournal journal(file_);
  const ProgressRecord r = sample(5);
  journal.record(r);
  EXPECT_EQ(journal.loadFor("rt1", r.route_fingerprint)->sequence, 5u);
  try {
    journal.loadFor("rt2", r.route_fingerprint);
    FAIL() << "rt2 resumed on rt1's journal";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("tractor_id"), std::string::npos) << e.what();
  }
  try {
    journal.loadFor("rt1", r.route_fingerprint + 1);
    FAIL() << "resumed on another plan";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("route_fingerprint"), std::string::npos) << e.what();
  }
}

TEST_F(ProgressJournalTest, CompletedOrOtherPlanIsNotResumedButAnotherTractorIsAnError) {
  ProgressJournal journal(file_);
  ProgressRecord r = sample(7);
  journal.record(r);
  std::string why;
  ASSERT_TRUE(journal.resumeFor("rt1", r.route_fingerprint, &why).has_value());  // unfinished: resumed
  EXPECT_EQ(why, "");
  EXPECT_FALSE(journal.resumeFor("rt1", r.route_fingerprint + 1, &why).has_value());
  EXPECT_NE(why.find("another plan"), std::string::npos) << why;
  r.completed = true;
  ++r.sequence;
  journal.record(r);
  EXPECT_TRUE(journal.load()->completed);  // round trip of the flag
  why.clear();
  EXPECT_FALSE(journal.resumeFor("rt1", r.route_fingerprint, &why).has_value());
  EXPECT_NE(why.find("completed job"), std::string::npos) << why;
  EXPECT_THROW(journal.resumeFor("rt2", r.route_fingerprint), InvalidInput);
  // A journal written before the flag existed (no completed line) loads as not completed.
  const std::string old = "tractor_coop_progress 1\ntractor_id rt1\nroute_fingerprint 5\nsegment_index 1\n"
                          "arc_length 2.5\nsequence 3\n";
  std::uint64_t h = 14695981039346656037ULL;
  for (unsigned char c : old) h = (h ^ c) * 1099511628211ULL;
  char sum[40];
  std::snprintf(sum, sizeof(sum), "checksum %016llx\n", static_cast<unsigned long long>(h));
  writeAll(file_, old + sum);
  ASSERT_TRUE(journal.resumeFor("rt1", 5).has_value());
  EXPECT_FALSE(journal.load()->completed);
}

TEST_F(ProgressJournalTest, ClearStartsOver) {
  ProgressJournal journal(file_);
  journal.record(sample(3));
  journal.clear();
  EXPECT_FALSE(journal.load().has_value());
  journal.clear();  // clearing twice is fine
}

TEST_F(ProgressJournalTest, InvalidRecordsAndMissingDirectoryAreErrors) {
  ProgressJournal journal(file_);
  ProgressRecord r = sample(1);
  r.arc_length = std::nan("");
  EXPECT_THROW(journal.record(r), InvalidInput);
  r = sample(1);
  r.arc_length = -0.5;
  EXPECT_THROW(journal.record(r), InvalidInput);
  r = sample(1);
  r.tractor_id = "";
  EXPECT_THROW(journal.record(r), InvalidInput);
  EXPECT_FALSE(journal.load().has_value());  // nothing half-written
  ProgressJournal nowhere(dir_ + "/missing_dir/rt1.journal");
  try {
    nowhere.record(sample(1));
    FAIL() << "recorded into a missing directory";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("missing_dir"), std::string::npos) << e.what();
  }
}

TEST(RouteFingerprint, ChangesWithTheRouteAndNotOtherwise) {
  const TractorRoute a = twoSegmentRoute();
  TractorRoute b = twoSegmentRoute();
  EXPECT_EQ(routeFingerprint(a), routeFingerprint(b));
  b.segments[1].points[4].y = 0.01;  // one point moved by 1 cm
  EXPECT_NE(routeFingerprint(a), routeFingerprint(b));
  TractorRoute c = twoSegmentRoute();
  c.tractor_id = "rt2";
  EXPECT_NE(routeFingerprint(a), routeFingerprint(c));
  TractorRoute d = twoSegmentRoute();
  d.segments[1].next_swath = 2;
  EXPECT_NE(routeFingerprint(a), routeFingerprint(d));
}

// A writer recording as fast as it can is SIGKILLed at an arbitrary instant. The journal must then
// hold a complete record no older than the last one the writer reported durable (record() returned).
TEST_F(ProgressJournalTest, SurvivesSigkillOfTheWriter) {
  for (int round = 0; round < 5; ++round) {
    int acks[2];
    ASSERT_EQ(::pipe(acks), 0);
    const pid_t child = ::fork();
    ASSERT_GE(child, 0);
    if (child == 0) {
      ::close(acks[0]);
      ProgressJournal journal(file_);
      for (std::uint64_t seq = 1;; ++seq) {
        journal.record(sample(seq));
        if (::write(acks[1], &seq, sizeof(seq)) != static_cast<ssize_t>(sizeof(seq))) ::_exit(3);
      }
    }
    ::close(acks[1]);
    std::uint64_t acked = 0;
    const std::uint64_t kill_after = 20 + 7 * static_cast<std::uint64_t>(round);
    while (acked < kill_after) {
      ASSERT_EQ(::read(acks[0], &acked, sizeof(acked)), static_cast<ssize_t>(sizeof(acked)));
    }
    ASSERT_EQ(::kill(child, SIGKILL), 0);  // the writer is most likely inside record() now
    int status = 0;
    ASSERT_EQ(::waitpid(child, &status, 0), child);
    ASSERT_TRUE(WIFSIGNALED(status));
    ::close(acks[0]);

    const auto r = ProgressJournal(file_).load();
    ASSERT_TRUE(r.has_value());
    EXPECT_GE(r->sequence, acked);
    const ProgressRecord expected = sample(r->sequence);  // internally consistent, not mixed records
    EXPECT_EQ(r->segment_index, expected.segment_index);
    EXPECT_EQ(r->arc_length, expected.arc_length);
    ProgressJournal(file_).clear();
  }
}

}  // namespace
}  // namespace tractor_coop

namespace tractor_coop {
namespace {

TractorRoute passTurnPass() {
  TractorRoute route;
  route.tractor_id = "rt1";
  for (int k = 0; k < 3; ++k) {
    Segment seg;
    seg.kind = k == 1 ? Segment::Kind::Turn : Segment::Kind::Pass;
    seg.swath = k == 2 ? 1 : 0;
    seg.next_swath = k == 1 ? 1 : -1;
    for (int i = 0; i <= 20; ++i) {
      TrajectoryPoint p;
      p.x = 0.5 * i;
      p.y = 2.2 * k;
      p.s = 0.5 * i;
      seg.points.push_back(p);
    }
    route.segments.push_back(seg);
  }
  return route;
}

TEST(RemainingRoute, StartsAtTheJournaledSegmentAndPiece) {
  const TractorRoute route = passTurnPass();
  const TractorRoute rest = remainingRoute(route, 1, 3.2, "journal");
  ASSERT_EQ(rest.segments.size(), 2u);
  EXPECT_EQ(rest.tractor_id, "rt1");
  EXPECT_EQ(rest.segments[0].kind, Segment::Kind::Turn);
  // The piece [3.0, 3.5] holding s = 3.2 is kept; s values are those of the full route.
  EXPECT_DOUBLE_EQ(rest.segments[0].points.front().s, 3.0);
  EXPECT_EQ(rest.segments[0].points.size(), 15u);
  EXPECT_DOUBLE_EQ(rest.segments[0].length(), route.segments[1].length());
  EXPECT_EQ(rest.segments[1].points.size(), route.segments[2].points.size());
  // At a point exactly: that point starts the rest; at or past the end: the last piece stays.
  EXPECT_DOUBLE_EQ(remainingRoute(route, 0, 3.0, "j").segments[0].points.front().s, 3.0);
  EXPECT_EQ(remainingRoute(route, 2, 99.0, "j").segments[0].points.size(), 2u);
  EXPECT_EQ(remainingRoute(route, 0, 0.0, "j").segments[0].points.size(), 21u);
}

TEST(RemainingRoute, RejectsPositionsOutsideTheRoute) {
  const TractorRoute route = passTurnPass();
  try {
    remainingRoute(route, 3, 0.0, "progress journal f");
    FAIL() << "segment 3 of 3 accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("progress journal f.segment_index"), std::string::npos) << e.what();
  }
  EXPECT_THROW(remainingRoute(route, 0, std::nan(""), "j"), InvalidInput);
}

TEST(ProgressAlong, ProjectsOntoTheLegOnly) {
  Segment seg;
  // Forward along x to 5 m, then back over the same track (a reversing leg) from index 11 on.
  for (int i = 0; i <= 10; ++i) seg.points.push_back({0.5 * i, 0.0, 0.0, 0.0, 0.5 * i});
  for (int i = 1; i <= 10; ++i) seg.points.push_back({5.0 - 0.5 * i, 0.0, 0.0, 0.0, 5.0 + 0.5 * i});
  EXPECT_NEAR(progressAlong(seg, 0, 10, {1.3, 0.4}), 1.3, 1e-12);
  EXPECT_NEAR(progressAlong(seg, 10, 20, {1.3, 0.4}), 8.7, 1e-12);  // the same place on the way back
  EXPECT_NEAR(progressAlong(seg, 0, 10, {-3.0, 0.0}), 0.0, 1e-12);  // clamped to the leg
  EXPECT_NEAR(progressAlong(seg, 0, 10, {9.0, 0.0}), 5.0, 1e-12);
  EXPECT_NEAR(progressAlong(seg, 4, 4, {9.0, 0.0}), 2.0, 1e-12);    // a one-point leg
}

}  // namespace
}  // namespace tractor_coop
