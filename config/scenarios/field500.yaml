# Turn speed 1.9 km/h (calibrated): RT1's adjacent 9-state turn then lasts about 53 s in closed
# loop, cusps and dead time included (paper: 52.3 s). See docs/reproduction.md.
# Paper, "Conclusion": the adjacent-turn formation on 500 m rows improves the efficiency by 92.5 %.
name: field500
description: adjacent turns, rectangle model, 12 m spacing, 500 m rows
mode: formation
field: {type: rectangle, row_length: 500.0, swaths: 12, swath_width: 2.2, headland_depth: 7.0}
planner: {order: adjacent, turn_speed_kmh: 1.9}
baseline_planner: {require_turns_inside: false}  # the single tractor's first adjacent U-turn reaches 0.7 m beyond the side edge
tractors: {rt1: tractors/rt1.yaml, rt2: tractors/rt2.yaml}
formation: {set_spacing: 12.0}
cooperation: {safety_model: rectangle, zone_limit_rectangle: 0.5, prediction_horizon: 4.0}  # s: stop command to standstill = 1.8 s dead time + 2.1 s braking (0.83 m/s at 0.4 m/s^2), rounded up
sim: {seed: 1, time_limit: 14400.0}
