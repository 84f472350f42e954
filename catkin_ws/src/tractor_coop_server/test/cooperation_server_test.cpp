// CooperationServer without ROS: holds both tractors while the link is lost or a state is missing or
// stale, stops RT2 when the zones are too close, and otherwise decides exactly what the core's
// TurningCooperation decides for the same observations (the batch simulator's loop).
#include <gtest/gtest.h>

#include <cmath>

#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_core/planning/CoveragePlanner.hpp"
#include "tractor_coop_core/sim/Scenario.hpp"
#include "tractor_coop_server/CooperationServer.hpp"

namespace {

using tractor_coop::TractorObservation;
using tractor_coop_server::CooperationServer;
using tractor_coop_server::ServerCycle;
using tractor_coop_server::ServerOptions;

struct Job {
  tractor_coop::ScenarioOptions sc;
  tractor_coop::Plan plan;
};

const Job& job() {
  static const Job j = [] {
    Job k;
    k.sc = tractor_coop::ScenarioOptions::fromFile(std::string(TRACTOR_COOP_REPO_DIR) +
                                                   "/config/scenarios/adjacent_rectangle.yaml");
    k.plan = tractor_coop::planFormation(k.sc.field, k.sc.plan);
    return k;
  }();
  return j;
}

CooperationServer makeServer(ServerOptions o = {}) {
  const Job& j = job();
  return CooperationServer(o, j.sc.cooperation, j.sc.formation, j.sc.rt1.footprint, j.sc.rt2.footprint,
                           j.plan.route("rt1"), j.plan.route("rt2"));
}

// A tractor on pass 0 of its route at `along` metres from the pass start, working.
TractorObservation onFirstPass(const std::string& id, double along, double speed = 0.5) {
  const tractor_coop::TractorRoute& r = job().plan.route(id);
  const auto& pts = r.segments.front().points;
  const Eigen::Vector2d a(pts.front().x, pts.front().y), b(pts.back().x, pts.back().y);
  const Eigen::Vector2d u = (b - a).normalized();
  TractorObservation o;
  const Eigen::Vector2d p = a + along * u;
  o.pose = {p.x(), p.y(), std::atan2(u.y(), u.x())};
  o.speed = speed;
  o.pass_index = 0;
  return o;
}

// The server held both tractors instead of cooperating, and its hold_reason starts with `reason`.
void expectBothHeld(const ServerCycle& c, const std::string& reason) {
  EXPECT_FALSE(c.cooperated);
  EXPECT_TRUE(c.rt1.stop);
  EXPECT_TRUE(c.rt2.stop);
  EXPECT_EQ(c.hold_reason.rfind(reason, 0), 0u) << c.hold_reason;
}

TEST(PassTable, GivesEachPassIndexTheRoutesPassEndPoints) {
  const tractor_coop::TractorRoute& r = job().plan.route("rt1");
  const tractor_coop_server::PassTable table(r);
  int ordinal = 0;
  for (const auto& seg : r.segments) {
    if (seg.kind != tractor_coop::Segment::Kind::Pass) continue;
    TractorObservation o;
    o.pass_index = ordinal++;
    table.fill(o);
    EXPECT_EQ(o.pass_start.x(), seg.points.front().x);
    EXPECT_EQ(o.pass_start.y(), seg.points.front().y);
    EXPECT_EQ(o.pass_end.x(), seg.points.back().x);
    EXPECT_EQ(o.pass_end.y(), seg.points.back().y);
  }
  EXPECT_EQ(static_cast<int>(table.size()), ordinal);
  TractorObservation before;
  before.pass_index = -1;  // before the first pass: measured against pass 0
  table.fill(before);
  EXPECT_EQ(before.pass_start.x(), r.segments.front().points.front().x);
}

TEST(CooperationServer, HoldsBothUntilBothStatesArrive) {
  CooperationServer s = makeServer();
  ServerCycle c = s.cycle(0.0, true);
  EXPECT_FALSE(c.cooperated);
  EXPECT_TRUE(c.rt1.stop);
  EXPECT_TRUE(c.rt2.stop);
  EXPECT_EQ(c.hold_reason, "no state from rt1 yet");
  s.observeRt1(onFirstPass("rt1", 20.0), 0.0);
  c = s.cycle(0.1, true);
  EXPECT_TRUE(c.rt2.stop);
  EXPECT_EQ(c.hold_reason, "no state from rt2 yet");
}

TEST(CooperationServer, CooperatesWhenLinkHealthyAndStatesFresh) {
  CooperationServer s = makeServer();
  s.observeRt1(onFirstPass("rt1", 20.0), 1.0);
  s.observeRt2(onFirstPass("rt2", 8.0), 1.0);
  const ServerCycle c = s.cycle(1.1, true);
  EXPECT_TRUE(c.cooperated);
  EXPECT_TRUE(c.hold_reason.empty());
  EXPECT_FALSE(c.rt1.stop);
  EXPECT_FALSE(c.rt2.stop);
  EXPECT_TRUE(c.status.formation_active);
  EXPECT_GT(c.status.zone_distance, c.status.zone_limit);
  EXPECT_GT(c.antenna_distance, 5.0);
}

TEST(CooperationServer, LinkLostStopsBothAndResumesWhenHealthy) {
  CooperationServer s = makeServer();
  s.observeRt1(onFirstPass("rt1", 20.0), 1.0);
  s.observeRt2(onFirstPass("rt2", 8.0), 1.0);
  ServerCycle c = s.cycle(1.1, false);
  EXPECT_FALSE(c.cooperated);
  EXPECT_FALSE(c.link_ok);
  EXPECT_TRUE(c.rt1.stop);
  EXPECT_TRUE(c.rt2.stop);
  EXPECT_EQ(c.rt1.wait_reason, "link lost");
  EXPECT_EQ(c.rt2.wait_reason, "link lost");
  c = s.cycle(1.2, true);
  EXPECT_TRUE(c.cooperated);
  EXPECT_FALSE(c.rt2.stop);
}

TEST(CooperationServer, StaleStateHoldsBothAndNamesTheTractor) {
  ServerOptions o;
  o.state_timeout = 0.5;
  CooperationServer s = makeServer(o);
  s.observeRt1(onFirstPass("rt1", 20.0), 1.0);
  s.observeRt2(onFirstPass("rt2", 8.0), 1.5);
  EXPECT_TRUE(s.cycle(1.5, true).cooperated);  // 0.5 s old: still fresh
  expectBothHeld(s.cycle(1.6, true), "rt1 state 0.60 s old");
}

TEST(CooperationServer, StopsRt2WhenZonesAreCloserThanTheLimit) {
  CooperationServer s = makeServer();
  // RT2 (pass 0 of its own route) drifted onto RT1's line 2 m behind it: the zones overlap.
  const TractorObservation o1 = onFirstPass("rt1", 20.0);
  TractorObservation o2 = onFirstPass("rt1", 18.0);
  s.observeRt1(o1, 1.0);
  s.observeRt2(o2, 1.0);
  const ServerCycle c = s.cycle(1.0, true);
  ASSERT_TRUE(c.cooperated);
  EXPECT_LT(c.status.zone_distance, c.status.zone_limit);
  EXPECT_TRUE(c.status.rt2_held_by_zone);
  EXPECT_TRUE(c.rt2.stop);
  EXPECT_FALSE(c.rt2.wait_reason.empty());
  EXPECT_FALSE(c.rt1.stop);
}

TEST(CooperationServer, DecidesExactlyWhatTheCoreDecidesForTheSameObservations) {
  const Job& j = job();
  CooperationServer s = makeServer();
  tractor_coop::TurningCooperation core(j.sc.cooperation, j.sc.formation, j.sc.rt1.footprint, j.sc.rt2.footprint);
  const tractor_coop_server::PassTable p1(j.plan.route("rt1")), p2(j.plan.route("rt2"));
  for (int k = 0; k < 50; ++k) {
    TractorObservation o1 = onFirstPass("rt1", 20.0 + 0.05 * k, 0.5);
    TractorObservation o2 = onFirstPass("rt2", 9.0 + 0.07 * k, 0.6);
    const double t = 0.1 * k;
    s.observeRt1(o1, t);
    s.observeRt2(o2, t);
    const ServerCycle c = s.cycle(t, true);
    p1.fill(o1);
    p2.fill(o2);
    const tractor_coop::CooperationOutput e = core.step(0.1, o1, o2);
    ASSERT_TRUE(c.cooperated);
    EXPECT_EQ(c.rt1.stop, e.rt1.stop);
    EXPECT_EQ(c.rt2.stop, e.rt2.stop);
    ASSERT_EQ(c.rt2.speed_setpoint.has_value(), e.rt2.speed_setpoint.has_value());
    if (e.rt2.speed_setpoint) {
      EXPECT_EQ(*c.rt2.speed_setpoint, *e.rt2.speed_setpoint);
    }
    EXPECT_EQ(c.rt2.speed_limit, e.rt2.speed_limit);
    EXPECT_EQ(c.status.zone_distance, e.status.zone_distance);
    EXPECT_EQ(static_cast<int>(c.status.step), static_cast<int>(e.status.step));
  }
}

TEST(CooperationServer, InvalidObservationHoldsBothInsteadOfThrowing) {
  CooperationServer s = makeServer();
  TractorObservation bad = onFirstPass("rt1", 20.0);
  bad.pose.x = std::nan("");
  s.observeRt1(bad, 1.0);
  s.observeRt2(onFirstPass("rt2", 8.0), 1.0);
  expectBothHeld(s.cycle(1.0, true), "invalid state: ");
}

TEST(ServerOptions, RejectsBadPeriodAndTimeoutNamingThem) {
  ServerOptions o;
  o.period = 0.0;
  try {
    o.validate();
    FAIL() << "period 0 accepted";
  } catch (const tractor_coop::InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("server.period"), std::string::npos) << e.what();
  }
  o.period = 0.1;
  o.state_timeout = 0.05;  // shorter than one cycle
  EXPECT_THROW(o.validate(), tractor_coop::InvalidInput);
}

}  // namespace
