# Turn speed 1.9 km/h (calibrated): RT1's adjacent 9-state turn then lasts about 53 s in closed
# loop, cusps and dead time included (paper: 52.3 s). See docs/reproduction.md.
# Paper, "Skip path turn simulation" (Fig. 10-13, Table 1 rows "skip 1 path" and "skip 2 path"): its
# one skip run, 6 paths in the Eq. 16 order 1 -> 4 -> 2 -> 5 -> 3 -> 6 (m = 5), always turning the
# same way, alternately over 1 path (8.8 m) and over 2 paths (13.2 m), C->D forward. Table 1's two
# rows are the two kinds of turn: over 1 path RT1 17.6 s, RT2 16.2 s (min robot / zone distance
# 5.2 / 0.76 m); over 2 paths 12.4 s, 11.2 s (7.8 / 1.62 m). docs/reproduction.md splits ours so.
name: skip1
description: skip-1 pass order (nine-step turns, C->D forward), rectangle safety model
mode: formation
field: fields/paper.yaml
# Turn: the paper's one nine-step turn for every w (Fig. 4): with w >= 2r only C->D is forward
# (T_F 4), T_F 6-8 (settle to F, back to E, re-initialise) stay, as in its deadlock text (T_F 7).
# Side: fixed (RT1 high-y): the only rule that keeps both tractors' turns >= 8 m wide in skip 1
# on 6 paths, as the paper says its skip turns were; `inner` gives RT1 a reversing 6.6 m turn
# (docs/reproduction.md has both measured).
planner: {order: skip, skip: 1, turn_speed_kmh: 1.9, turn_type: u_turn, formation_side: fixed}
baseline_planner: {order: adjacent, require_turns_inside: false}  # baseline = single.yaml: adjacent swaths; its first U-turn reaches 0.7 m beyond the side edge
tractors: {rt1: tractors/rt1.yaml, rt2: tractors/rt2.yaml}
formation: {set_spacing: 12.0}
cooperation: {safety_model: rectangle, zone_limit_rectangle: 0.5, prediction_horizon: 4.0}  # s: stop command to standstill = 1.8 s dead time + 2.1 s braking (0.83 m/s at 0.4 m/s^2), rounded up
sim: {seed: 1}
