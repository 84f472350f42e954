# Turn speed 1.9 km/h (calibrated): RT1's adjacent 9-state turn then lasts about 53 s in closed
# loop, cusps and dead time included (paper: 52.3 s). See docs/reproduction.md.
# Paper, "Skip path turn simulation", skipping 1 path (Fig. 12, 13b, Table 1 second row):
# forward-only turns over 8.8 m. Paper: waits RT1 17.6 s, RT2 16.2 s; min zone distance 0.76 m.
name: skip1
description: skip-1 pass order (forward turns), rectangle safety model
mode: formation
field: fields/paper.yaml
planner: {order: skip, skip: 1, turn_speed_kmh: 1.9}
baseline_planner: {order: adjacent, require_turns_inside: false}  # baseline = single.yaml: adjacent swaths; its first U-turn reaches 0.7 m beyond the side edge
tractors: {rt1: tractors/rt1.yaml, rt2: tractors/rt2.yaml}
formation: {set_spacing: 12.0}
cooperation: {safety_model: rectangle, zone_limit_rectangle: 0.5, prediction_horizon: 4.0}  # s: stop command to standstill = 1.8 s dead time + 2.1 s braking (0.83 m/s at 0.4 m/s^2), rounded up
sim: {seed: 1}
