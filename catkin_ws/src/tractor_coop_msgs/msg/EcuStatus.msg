# The (stub) tractor ECU's view of its command link, published every ECU status cycle.
std_msgs/Header header
bool commands_lost           # no valid guidance + speed command within the command timeout
bool holding                 # the ECU holds the tractor (commands lost, brake on, engine stopped)
string reason                # why it holds ("" otherwise)
time last_valid_command      # when the last valid command arrived (0 = never)
time hold_started            # when the current hold began (0 = not holding)
float64 speed                # m/s, signed, actual wheel-based speed
uint64 frames_received
uint64 frames_rejected
