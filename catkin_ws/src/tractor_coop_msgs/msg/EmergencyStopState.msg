# The navigator's emergency stop latch (topic `estop_state`, latched, on every change and at 1 Hz).
std_msgs/Header header
bool engaged                 # the tractor is held by the emergency stop
string source                # who engaged it ("" while released)
string reason
time engaged_at              # when it engaged (0 while released)
uint32 engagements           # e-stops since the navigator started
uint32 resumes               # explicit resumes accepted since the navigator started
string bus_stop_sources      # CAN sources whose stop frame (PGN 0xFD02) is still in force, e.g. "0x2A"
