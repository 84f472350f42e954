#pragma once

#include <optional>
#include <string>
#include <vector>

#include "tractor_coop_core/common/Validate.hpp"
#include "tractor_coop_core/coop/TurningCooperation.hpp"
#include "tractor_coop_core/planning/Trajectory.hpp"

namespace tractor_coop_server {

/// Settings of the cooperation server; validate() throws InvalidInput naming the field.
struct ServerOptions {
  double period = 0.1;         ///< s, cooperation cycle (the batch simulator's sim.coop_period)
  double state_timeout = 0.5;  ///< s, a tractor state older than this holds both tractors
  Eigen::Vector2d rt1_antenna{0.9, 0.0};  ///< GNSS antenna in RT1's base_link (x, y), m: antenna distance
  Eigen::Vector2d rt2_antenna{0.9, 0.0};
  void validate(const std::string& name = "server") const;
};

/// Pass ordinal -> pass end points of one route (the Observation pass contract), so a state that
/// carries only the pass index (the link's tractor_state_t) gets the same geometry the batch
/// simulator and the navigator use.
class PassTable {
 public:
  explicit PassTable(const tractor_coop::TractorRoute& route);
  /// Sets pass_start/pass_end from pass_index (clamped to the route's passes; -1 -> first pass).
  void fill(tractor_coop::TractorObservation& observation) const;
  std::size_t size() const { return passes_.size(); }

 private:
  struct Pass {
    Eigen::Vector2d start, end;
  };
  std::vector<Pass> passes_;
};

/// What the server decided in one cycle.
struct ServerCycle {
  tractor_coop::CooperationCommand rt1;  ///< for RT1 (sent over the link)
  tractor_coop::CooperationCommand rt2;  ///< for RT2 (local)
  bool cooperated = false;               ///< the core cooperation ran (status is valid)
  tractor_coop::CooperationStatus status;
  bool link_ok = false;
  double antenna_distance = 0.0;         ///< m, between the two GNSS antennas (0 until both are known)
  std::string hold_reason;               ///< why both are held without cooperating ("" if cooperated)
};

/// The cooperation server without ROS: the latest observation of each tractor in (RT1's through
/// the link, RT2's locally), one TurningCooperation cycle per call at a fixed period out, exactly
/// as the batch simulator drives it. It holds both tractors (stop, reason) instead of cooperating
/// while the link is not healthy ("link lost"), while a state is missing or older than
/// state_timeout, when an observation is invalid, or after a deadlock; the core's state (zone
/// hysteresis, formation PID, deadlock timer) is only advanced on cycles that cooperate.
class CooperationServer {
 public:
  /// `rt1_route` / `rt2_route` give the pass geometry (copied). Validates all options.
  CooperationServer(const ServerOptions& options, const tractor_coop::CooperationOptions& cooperation,
                    const tractor_coop::FormationOptions& formation, const tractor_coop::TractorFootprint& rt1,
                    const tractor_coop::TractorFootprint& rt2, const tractor_coop::TractorRoute& rt1_route,
                    const tractor_coop::TractorRoute& rt2_route);

  /// Latest observation of RT1 / RT2, received at `received_s` on the server's clock. Pass
  /// geometry is taken from the route by pass index.
  void observeRt1(tractor_coop::TractorObservation observation, double received_s);
  void observeRt2(tractor_coop::TractorObservation observation, double received_s);

  /// One cycle at server time `now_s`; `link_healthy` is the link watchdog's verdict.
  ServerCycle cycle(double now_s, bool link_healthy);

  const ServerOptions& options() const { return options_; }
  const tractor_coop::CooperationOptions& cooperationOptions() const { return coop_.options(); }

 private:
  struct Latest {
    std::optional<tractor_coop::TractorObservation> observation;
    double received_s = 0.0;
  };
  std::string staleReason(const char* id, const Latest& latest, double now_s) const;

  ServerOptions options_;
  tractor_coop::TurningCooperation coop_;
  PassTable rt1_passes_;
  PassTable rt2_passes_;
  Latest rt1_;
  Latest rt2_;
  std::string deadlock_;  // set once deadlocked: both stay held
};

}  // namespace tractor_coop_server
