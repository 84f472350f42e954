# Turn speed 1.9 km/h (calibrated): RT1's adjacent 9-state turn then lasts about 53 s in closed
# loop, cusps and dead time included (paper: 52.3 s). See docs/reproduction.md.
# Paper, "Turning to an adjacent path", rectangle model (Fig. 8-9, Table 1 first row).
# Paper: waits RT1 25.5 s, RT2 24.4 s per turn; 19.8 min for both vs 34.5 min alone (E_w 74.2 %);
# minimum robot distance 5.18 m, minimum zone distance 0.76 m.
name: adjacent_rectangle
description: adjacent turns (9-state U-turn with reversing), rectangle safety model, 0.5 m limit
mode: formation
field: fields/paper.yaml
planner: {order: adjacent, turn_speed_kmh: 1.9}
baseline_planner: {require_turns_inside: false}  # the single tractor's first adjacent U-turn reaches 0.7 m beyond the side edge
tractors: {rt1: tractors/rt1.yaml, rt2: tractors/rt2.yaml}
formation: {set_spacing: 12.0}
cooperation: {safety_model: rectangle, zone_limit_rectangle: 0.5, prediction_horizon: 4.0}  # s: stop command to standstill = 1.8 s dead time + 2.1 s braking (0.83 m/s at 0.4 m/s^2), rounded up
sim: {seed: 1}
