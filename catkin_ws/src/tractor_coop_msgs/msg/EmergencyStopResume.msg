# The explicit resume after an emergency stop (topic `estop_resume`). A separate type from
# EmergencyStop on purpose: a resume can never be published on the e-stop topic by mistake.
# Refused (logged, the stop stays) while a stop frame on the tractor's CAN bus is still in force.
std_msgs/Header header
string source                # who resumed: "operator", "link rt1", ...
