# Command from the cooperation server to one tractor's navigator.
std_msgs/Header header
string tractor_id
float64 speed_limit          # m/s, >= 0; the navigator drives at min(plan speed, speed_limit)
bool stop                    # hold still until a command with stop = false
bool skip_turn_step          # abandon the current turn step (T_F 7 -> 8, deadlock avoidance)
string reason                # why (wait reason, "link lost", ...)
