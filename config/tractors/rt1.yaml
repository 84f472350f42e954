# RT1: wheel-type robot tractor of Zhang & Noguchi 2016 (61.0 kW commercial tractor, Yang & Noguchi 2014).
# SI units; speeds in *_kmh keys, angles in *_deg keys. "paper" = Zhang & Noguchi 2016; "typical" = a
# commercial tractor of this class (55-65 kW, 2.8 t), used where the paper gives no figure.
id: rt1
type: wheel            # rt2: half_crawler
body: {length: 3.9, width: 1.75, height: 2.62, mass: 2840.0}   # paper, m and kg
footprint: {l_width: 2.3, l_front: 3.0, l_rear: 2.7}            # paper: safety zone, m from base_link
vehicle:
  wheelbase: 2.05             # typical for the class (2.0-2.2 m), m
  min_turn_radius: 4.0        # paper: turning radius r of the U-turn, m
  max_steer_angle_deg: 30.0   # typical; with the wheelbase gives 3.55 m, a margin below the 4 m plan radius
  max_steer_rate_deg: 25.0    # typical electro-hydraulic auto-steer valve, deg/s
  steer_gain: 1.0             # wheels: no slip in the kinematic model
  speed_time_constant: 0.8    # typical engine/transmission response at tillage load, s
  dead_time: 1.8              # paper: "delay between command and response is about 1.8 s", s
  max_speed_kmh: 15.0         # paper: v_max of the tractor in Eq. 17
  max_accel: 0.3              # typical gentle start with an implement, m/s^2
  max_decel: 0.4              # paper: stops from ~1 m/s within t_EM_stop = 2.5 s (Eq. 17, 8 m minimum), m/s^2
  work_speed_kmh: 3.0         # paper: rotary tillage speed
  robot_max_speed_kmh: 3.5    # paper: maximum velocity of the robot in formation control
gnss:
  antenna_offset: [0.9, 0.0, 2.62]  # typical: roof of the cab, ahead of the rear axle; z = body height, m
  rtk_noise_std: 0.025              # paper: RTK-GPS guidance error 2-3 cm (per axis), m
  rtk_noise_correlation_time: 0.0   # white per epoch; > 0 gives Gauss-Markov noise (see docs/tracking.md), s
  float_noise_std: 0.3              # typical RTK float solution, m
  heading_noise_std_deg: 0.2        # typical fibre-optic/MEMS IMU heading aided by GNSS
  heading_bias_deg: 0.0
  period: 0.1                       # 10 Hz receiver, s
tracker:
  bandwidth: 0.6                # lateral response natural frequency per metre travelled, 1/m
  damping: 0.8
  max_approach_angle_deg: 35.0  # heading asked for at most to close a large lateral error
  curvature_preview_time: 0.5   # about half the 1.1 s the steering needs from straight to 4 m radius, s
  dead_time_compensation: true  # Smith predictor over the actuator dead time
  stop_decel: 0.25              # planned deceleration into cusps and the route end (< max_decel), m/s^2
  creep_speed: 0.05             # m/s
  end_tolerance: 0.05           # m
  steer_ready_tolerance: 0.03   # 1/m
