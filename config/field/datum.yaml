# The field's geodetic datum: where the map frame lies on the Earth (tractor_coop_gnss gnss_input).
# The map origin is the field corner the planner's field starts at (config/fields/*.yaml: x along
# the rows, y across, swath 0 on the low-y side); map_yaw_deg is the direction of the rows, measured
# counter-clockwise from east (ENU). Survey the corner once with the RTK rover (docs/deployment.md)
# and put its WGS84 latitude, longitude and ellipsoidal height here. The values below are an example
# field near Sapporo (Hokkaido University's experimental farm), rows running north-north-east.
gnss_input:
  datum:
    latitude_deg: 43.0735100     # WGS84, degrees north
    longitude_deg: 141.3383200   # WGS84, degrees east
    altitude: 42.5               # ellipsoidal height of the corner, m
  map_yaw_deg: 72.0              # rows 72 deg counter-clockwise from east (18 deg east of north)
  imu_yaw_offset_deg: 0.0        # IMU x axis relative to base_link x (mounting), deg
  min_fix_status: 2              # sensor_msgs/NavSatStatus: 2 = GBAS_FIX, how RTK drivers report RTK fixed
  max_horizontal_std: 0.05       # m, reject fixes whose reported covariance is worse (RTK float: ~0.3 m)
  max_speed_kmh: 18.0            # km/h, fastest plausible motion between two fixes (tractor max 15 km/h)
  max_jump: 0.5                  # m beyond that: a jump (wrong ambiguity fix, multipath) stops the tractor
  max_held_travel: 4.0           # m, farthest the held tractor rolls after the last good fix (stopping distance)
  imu_timeout: 0.5               # s, an older IMU orientation makes the pose degraded
  recover_epochs: 10             # good fixes in a row (1 s at 10 Hz) before steering again
