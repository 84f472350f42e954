# Paper, skipping 2 paths (Fig. 11, 13a, Table 1 third row): forward turns over 13.2 m.
# Paper: waits RT1 12.4 s, RT2 11.2 s; min robot distance 7.8 m, min zone distance 1.62 m.
name: skip2
description: skip-2 pass order (forward turns), rectangle safety model
mode: formation
field: fields/paper.yaml
planner: {order: skip, skip: 2}
baseline_planner: {order: adjacent, require_turns_inside: false}  # baseline = single.yaml: adjacent swaths; its first U-turn reaches 0.7 m beyond the side edge
tractors: {rt1: tractors/rt1.yaml, rt2: tractors/rt2.yaml}
formation: {set_spacing: 12.0}
cooperation: {safety_model: rectangle, zone_limit_rectangle: 0.5}
sim: {seed: 1}
