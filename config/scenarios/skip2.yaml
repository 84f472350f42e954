# Turn speed 1.9 km/h (calibrated): RT1's adjacent 9-state turn then lasts about 53 s in closed
# loop, cusps and dead time included (paper: 52.3 s). See docs/reproduction.md.
# A wider skip order than the paper ran: every turn skips at least 2 paths (over 3 and 2 paths
# alternately, 17.6 m and 13.2 m, C->D forward). 6 formation passes admit no such order (Eq. 15:
# m n + 1 passes with m = 7), so this field has 8 (16 swaths). The paper's "skip 2 path" row of
# Table 1 is the turns over 2 paths of its one skip run (skip1.yaml), not a run of this order.
# Also the scenario of the ROS-graph agreement test (tractor_coop_sim/test/sim_agreement.test).
name: skip2
description: skip-2 pass order (nine-step turns, C->D forward), rectangle safety model
mode: formation
field: {type: rectangle, row_length: 100.0, swaths: 16, swath_width: 2.2, headland_depth: 7.0}
# Turn: the paper's one nine-step turn for every w (Fig. 4): with w >= 2r only C->D is forward
# (T_F 4), T_F 6-8 (settle to F, back to E, re-initialise) stay, as in its deadlock text (T_F 7).
# Side: fixed (RT1 high-y): the only rule that keeps both tractors' turns >= 8 m wide in skip 1
# on 6 paths, as the paper says its skip turns were; `inner` gives RT1 a reversing 6.6 m turn
# (docs/reproduction.md has both measured).
planner: {order: skip, skip: 2, turn_speed_kmh: 1.9, turn_type: u_turn, formation_side: fixed}
baseline_planner: {order: adjacent, require_turns_inside: false}  # baseline = single.yaml: adjacent swaths; its first U-turn reaches 0.7 m beyond the side edge
tractors: {rt1: tractors/rt1.yaml, rt2: tractors/rt2.yaml}
formation: {set_spacing: 12.0}
cooperation: {safety_model: rectangle, zone_limit_rectangle: 0.5, prediction_horizon: 4.0}  # s: stop command to standstill = 1.8 s dead time + 2.1 s braking (0.83 m/s at 0.4 m/s^2), rounded up
sim: {seed: 1}
