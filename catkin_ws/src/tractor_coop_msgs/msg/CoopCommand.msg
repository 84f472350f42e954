# Command from the cooperation server (or the link watchdog) to one tractor's navigator.
std_msgs/Header header
string tractor_id
bool stop                    # hold still (brake to standstill) until a command with stop = false
float64 speed_setpoint       # m/s >= 0, formation control's V_i on working passes; NaN = plan speed
float64 speed_limit          # m/s >= 0, cap on the speed magnitude; +Inf = none
bool skip_turn_step          # abandon the reverse leg (T_F 7 -> 8, deadlock avoidance); acted on in T_F 7 only
string reason                # why it is held ("" otherwise): wait reason, "link lost", ...
