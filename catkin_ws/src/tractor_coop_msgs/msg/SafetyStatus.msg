# Cooperation server's view of the pair, published at its fixed rate.
std_msgs/Header header
string model                 # "circle" | "rectangle"
float64 zone_distance        # m, minimum distance between the safety zones (circle: may be < 0)
float64 zone_limit           # m, stop-and-wait threshold
float64 antenna_distance     # m, distance between the two GNSS antennas
float64 spacing              # m, longitudinal spacing d (Eq. 13)
int32 coop_step              # 0 formation on a pass, 1..4 turning cooperation step (paper)
string rt1_wait_reason       # "" when RT1 is not held
string rt2_wait_reason
bool link_ok
