# State of one tractor as its navigator sees it. SI units, map frame (REP 105).
std_msgs/Header header        # stamp: time of the pose estimate; frame_id: map
string tractor_id             # "rt1", "rt2"
geometry_msgs/Pose2D pose     # base_link (rear-axle centre) in map; theta = yaw, counter-clockwise
float64 speed                 # m/s, signed: < 0 reversing
float64 curvature             # 1/m, + = left (REP 103)
int32 segment_index           # index into the route's segments (pass, turn, pass, ...); -1 before start
int32 pass_index              # 0-based ordinal of the pass in this tractor's route: the pass worked, or
                              # while turning (turn_state 1..9) the pass being turned away from
geometry_msgs/Point pass_start  # (x0, y0) of that pass in map (Eq. 13); z = 0
geometry_msgs/Point pass_end    # (x0', y0')
int32 swath                   # 0-based swath index being worked (or left, in a turn)
uint8 turn_state              # T_F of the paper: 0 working on a pass, 1..9 headland turn states
float64 d1                    # distance to the end of the current pass along it, m (Eq. 13)
float64 lateral_error         # signed cross-track error to the planned path, m (+ = left of path)
bool stopped                  # holding still on a command (cooperation, link, ECU, GNSS)
bool route_done
string status                 # short human-readable reason when stopped ("" otherwise)
# Zone prediction inputs of the cooperation (tractor_coop_core coop/Observation.hpp, filled by
# observeFollower as in the batch simulator); pass_index, pass_start/end and turn_state are the
# vehicle's (dead time behind the commands), curvature the one the vehicle steers.
bool has_prediction           # the four fields below are filled (false: unknown, e.g. older senders)
float64 intended_speed        # m/s, signed speed driven unless held; NaN = unknown
float64 stop_distance         # m, still driven before the plan stops the tractor; +inf = unknown
float64 rollout_distance      # m, left to the cusp the vehicle still rolls to; +inf = unknown
float64 rest_distance         # m, still travelled if held from now (commands in flight + braking); +inf = unknown
