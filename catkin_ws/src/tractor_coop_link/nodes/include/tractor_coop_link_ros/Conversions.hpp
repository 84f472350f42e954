#pragma once

#include <diagnostic_msgs/DiagnosticArray.h>
#include <ros/time.h>

#include <cstdint>
#include <string>

#include <tractor_coop_lcm/coop_command_t.hpp>
#include <tractor_coop_lcm/tractor_state_t.hpp>

#include "tractor_coop_core/coop/Observation.hpp"
#include "tractor_coop_link/LinkStats.hpp"
#include "tractor_coop_msgs/CoopCommand.h"
#include "tractor_coop_msgs/TractorState.h"

namespace tractor_coop_link_ros {

/// Reason the link nodes put in a stop command while the link watchdog wants the tractor still.
constexpr const char* kLinkLostReason = "link lost";

/// CooperationCommand -> wire command: stop -> ACTION_STOP, else ACTION_RESUME; an empty setpoint
/// travels as NaN (= plan speed); skip_turn_step as skip_turn_state 7 (the only skippable step);
/// the reason is cut to the field's 47 bytes.
tractor_coop_lcm::coop_command_t toLcm(const tractor_coop::CooperationCommand& command, std::int64_t stamp_ns);
/// Wire command -> CooperationCommand. ACTION_NONE keeps `previous_stop` (the receiver's current
/// state); a non-finite or negative target_speed means the plan's speed; NaN/negative speed_limit
/// is treated as 0 (stand still: never trust a broken limit to mean "none").
tractor_coop::CooperationCommand fromLcm(const tractor_coop_lcm::coop_command_t& command, bool previous_stop);

/// CooperationCommand <-> tractor_coop_msgs/CoopCommand (NaN setpoint = plan speed, +Inf = no limit).
tractor_coop_msgs::CoopCommand toMessage(const tractor_coop::CooperationCommand& command,
                                         const std::string& tractor_id, const ros::Time& stamp);
tractor_coop::CooperationCommand fromMessage(const tractor_coop_msgs::CoopCommand& msg);

/// The navigator's state as sent over the link. d2 is not in the message: NaN. `link_lost` sets
/// FLAG_LINK_LOST (the sender's own watchdog view).
tractor_coop_lcm::tractor_state_t toLcm(const tractor_coop_msgs::TractorState& msg, bool link_lost);
/// Wire state -> TractorState of `tractor_id` in `frame_id`. The wire has no pass geometry:
/// pass_start/pass_end stay zero (the server fills them from the route); segment_index and swath -1.
tractor_coop_msgs::TractorState fromLcm(const tractor_coop_lcm::tractor_state_t& state, const std::string& tractor_id,
                                        const std::string& frame_id);

/// TractorState -> TractorObservation (pose, speed, pass contract, T_F, route_done); intended speed unknown.
tractor_coop::TractorObservation toObservation(const tractor_coop_msgs::TractorState& msg);

/// One DiagnosticStatus named `name` for a link endpoint: level OK when healthy, WARN while
/// waiting/recovering, ERROR when lost; values: state, rates, heartbeat age, RTT and one-way
/// latency estimate (RTT / 2), sent/accepted counts and one drop counter per reason.
diagnostic_msgs::DiagnosticStatus toDiagnostic(const tractor_coop::LinkStats& stats, const std::string& name);

}  // namespace tractor_coop_link_ros
