#include "tractor_coop_server/CooperationServer.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "tractor_coop_core/common/Validate.hpp"

namespace tractor_coop_server {

using tractor_coop::CooperationCommand;
using tractor_coop::TractorObservation;

void ServerOptions::validate(const std::string& name) const {
  tractor_coop::requireInRange(name + ".period", period, 0.01, 1.0);
  tractor_coop::requireInRange(name + ".state_timeout", state_timeout, period, 10.0);
}

PassTable::PassTable(const tractor_coop::TractorRoute& route) {
  for (const tractor_coop::Segment& seg : route.segments) {
    if (seg.kind != tractor_coop::Segment::Kind::Pass || seg.points.empty()) continue;
    passes_.push_back({{seg.points.front().x, seg.points.front().y}, {seg.points.back().x, seg.points.back().y}});
  }
  if (passes_.empty()) tractor_coop::failInput("route." + route.tractor_id, "0 passes", "must hold at least one pass");
}

void PassTable::fill(TractorObservation& o) const {
  const int last = static_cast<int>(passes_.size()) - 1;
  const Pass& p = passes_[static_cast<std::size_t>(std::clamp(o.pass_index, 0, last))];
  o.pass_start = p.start;
  o.pass_end = p.end;
}

CooperationServer::CooperationServer(const ServerOptions& options, const tractor_coop::CooperationOptions& cooperation,
                                     const tractor_coop::FormationOptions& formation,
                                     const tractor_coop::TractorFootprint& rt1, const tractor_coop::TractorFootprint& rt2,
                                     const tractor_coop::TractorRoute& rt1_route,
                                     const tractor_coop::TractorRoute& rt2_route)
    : options_(options), coop_(cooperation, formation, rt1, rt2), rt1_passes_(rt1_route), rt2_passes_(rt2_route) {
  options_.validate();
}

void CooperationServer::observeRt1(TractorObservation o, double received_s) {
  rt1_passes_.fill(o);
  rt1_ = {o, received_s};
}

void CooperationServer::observeRt2(TractorObservation o, double received_s) {
  rt2_passes_.fill(o);
  rt2_ = {o, received_s};
}

std::string CooperationServer::staleReason(const char* id, const Latest& latest, double now_s) const {
  if (!latest.observation) return std::string("no state from ") + id + " yet";
  const double age = now_s - latest.received_s;
  if (age > options_.state_timeout) {
    char buf[96];
    std::snprintf(buf, sizeof(buf), "%s state %.2f s old (limit %.2f s)", id, age, options_.state_timeout);
    return buf;
  }
  return "";
}

ServerCycle CooperationServer::cycle(double now_s, bool link_healthy) {
  ServerCycle out;
  out.link_ok = link_healthy;
  if (!link_healthy) {
    out.hold_reason = "link lost";
  } else if (!deadlock_.empty()) {
    out.hold_reason = deadlock_;
  } else {
    out.hold_reason = staleReason("rt1", rt1_, now_s);
    if (out.hold_reason.empty()) out.hold_reason = staleReason("rt2", rt2_, now_s);
  }
  if (rt1_.observation && rt2_.observation) {
    const auto antenna = [](const TractorObservation& o, const Eigen::Vector2d& offset) {
      const double c = std::cos(o.pose.yaw), s = std::sin(o.pose.yaw);
      return Eigen::Vector2d(o.pose.x + c * offset.x() - s * offset.y(), o.pose.y + s * offset.x() + c * offset.y());
    };
    out.antenna_distance = (antenna(*rt1_.observation, options_.rt1_antenna) -
                            antenna(*rt2_.observation, options_.rt2_antenna)).norm();
  }
  if (out.hold_reason.empty()) {
    try {
      const tractor_coop::CooperationOutput c = coop_.step(options_.period, *rt1_.observation, *rt2_.observation);
      out.rt1 = c.rt1;
      out.rt2 = c.rt2;
      out.status = c.status;
      out.cooperated = true;
      if (c.status.deadlocked) deadlock_ = "deadlock: " + c.rt1.wait_reason;
      return out;
    } catch (const tractor_coop::DeadlockError& e) {
      deadlock_ = std::string("deadlock: ") + e.what();
      out.hold_reason = deadlock_;
    } catch (const tractor_coop::InvalidInput& e) {
      out.hold_reason = std::string("invalid state: ") + e.what();
    }
  }
  CooperationCommand hold;
  hold.stop = true;
  hold.wait_reason = out.hold_reason;
  out.rt1 = hold;
  out.rt2 = hold;
  return out;
}

}  // namespace tractor_coop_server
