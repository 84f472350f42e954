# Engages the emergency stop of a tractor (topic `estop` in its namespace). Latched: the tractor
# stays stopped until an EmergencyStopResume arrives on `estop_resume`; silence never resumes it.
# Every message engages (repeating one is harmless). docs/faults.md.
std_msgs/Header header
string source                # who pressed it: "operator", "base_station", "link rt2", ...
string reason                # free text for the log and the state ("" allowed)
