# RT2: half-crawler robot tractor of Zhang & Noguchi 2016 (77.2 kW commercial semi-crawler tractor).
# SI units; speeds in *_kmh keys, angles in *_deg keys. "paper" = Zhang & Noguchi 2016; "typical" = a
# commercial half-crawler of this class (70-80 kW, 3.8 t), used where the paper gives no figure.
id: rt2
type: half_crawler
body: {length: 4.26, width: 1.81, height: 2.68, mass: 3820.0}  # paper, m and kg
footprint: {l_width: 2.3, l_front: 3.3, l_rear: 2.4}            # paper: safety zone, m from base_link
vehicle:
  wheelbase: 2.25             # typical: front axle to the crawler's turning centre, m
  min_turn_radius: 4.0        # paper: turning radius r of the U-turn, m
  max_steer_angle_deg: 35.0   # typical front-wheel lock of a semi-crawler
  max_steer_rate_deg: 20.0    # typical: heavier front end, slower valve, deg/s
  steer_gain: 0.85            # tracks resist turning: realised curvature is 85 % of the geometric one
  speed_time_constant: 1.2    # typical: heavier machine, s
  dead_time: 1.8              # paper: "delay between command and response is about 1.8 s", s
  max_speed_kmh: 15.0         # paper: v_max of the tractor in Eq. 17
  max_accel: 0.25             # typical, m/s^2
  max_decel: 0.4              # paper: stops from ~1 m/s within t_EM_stop = 2.5 s (Eq. 17, 8 m minimum), m/s^2
  work_speed_kmh: 3.0         # paper: rotary tillage speed
  robot_max_speed_kmh: 3.5    # paper: maximum velocity of the robot in formation control
gnss:
  antenna_offset: [1.0, 0.0, 2.68]  # typical: cab roof ahead of the crawler centre; z = body height, m
  rtk_noise_std: 0.025              # paper: RTK-GPS guidance error 2-3 cm (per axis), m
  rtk_noise_correlation_time: 0.0   # white per epoch; > 0 gives Gauss-Markov noise (see docs/tracking.md), s
  float_noise_std: 0.3              # typical RTK float solution, m
  heading_noise_std_deg: 0.2        # typical fibre-optic/MEMS IMU heading aided by GNSS
  heading_bias_deg: 0.0
  period: 0.1                       # 10 Hz receiver, s
tracker:
  bandwidth: 0.6                # lateral response natural frequency per metre travelled, 1/m
  damping: 0.8
  max_approach_angle_deg: 35.0
  curvature_preview_time: 0.8   # about half the 1.7 s straight-to-full-lock steering time, s
  dead_time_compensation: true
  stop_decel: 0.25              # m/s^2
  creep_speed: 0.05             # m/s
  end_tolerance: 0.05           # m
  steer_ready_tolerance: 0.03   # 1/m
