# Turn speed 1.9 km/h (calibrated): RT1's adjacent 9-state turn then lasts about 53 s in closed
# loop, cusps and dead time included (paper: 52.3 s). See docs/reproduction.md.
# Paper, "Turning to an adjacent path", circle model (Zhang & Noguchi 2016, Fig. 5-7, Table 1 last row):
# 6 formation passes (12 swaths of 2.2 m, 100 m rows) in the order 1..6, 12 m spacing.
# Paper: waits RT1 40.8 s, RT2 38.3 s per turn; minimum robot distance 6.6 m.
name: adjacent_circle
description: adjacent turns (9-state U-turn with reversing), circle safety model
mode: formation
field: fields/paper.yaml
planner: {order: adjacent, turn_speed_kmh: 1.9}
baseline_planner: {require_turns_inside: false}  # the single tractor's first adjacent U-turn reaches 0.7 m beyond the side edge
tractors: {rt1: tractors/rt1.yaml, rt2: tractors/rt2.yaml}
formation: {set_spacing: 12.0}
cooperation: {safety_model: circle, prediction_horizon: 4.0}  # s: stop command to standstill = 1.8 s dead time + 2.1 s braking (0.83 m/s at 0.4 m/s^2), rounded up
sim: {seed: 1}
