# Turn speed 1.9 km/h (calibrated): RT1's adjacent 9-state turn then lasts about 53 s in closed
# loop, cusps and dead time included (paper: 52.3 s). See docs/reproduction.md.
# Paper, "Turning to an adjacent path", circle model (Zhang & Noguchi 2016, Fig. 5-7, Table 1 last row):
# 6 formation passes (12 swaths, 100 m rows) in the order 1..6, 12 m spacing.
# Paper: waits RT1 40.8 s, RT2 38.3 s per turn; minimum robot distance 6.6 m.
# Swaths of 2.4 m, not the paper's 2.2 m: after each turn RT1 drives its next pass past RT2, which
# waits at the end of its own pass three swaths away. The Eq. 1 radii sum to 6.708 m, so on 2.2 m
# swaths (6.6 m) the circles overlap by construction (the paper's own run: robots 6.6 m apart) and
# the configuration is refused at load (checkPassClearance: 6.708 m + 2 x 0.1 m tracking allowance
# = 6.908 m needed). 2.4 m swaths give 7.2 m. docs/reproduction.md compares the waits.
name: adjacent_circle
description: adjacent turns (9-state U-turn with reversing), circle safety model, 2.4 m swaths
mode: formation
field: {type: rectangle, row_length: 100.0, swaths: 12, swath_width: 2.4, headland_depth: 7.0}
planner: {order: adjacent, turn_speed_kmh: 1.9}
baseline_planner: {require_turns_inside: false}  # the single tractor's first adjacent U-turn reaches beyond the side edge
tractors: {rt1: tractors/rt1.yaml, rt2: tractors/rt2.yaml}
formation: {set_spacing: 12.0}
cooperation: {safety_model: circle, prediction_horizon: 4.0}  # s: stop command to standstill = 1.8 s dead time + 2.1 s braking (0.83 m/s at 0.4 m/s^2), rounded up
sim: {seed: 1}
