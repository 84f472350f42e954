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
