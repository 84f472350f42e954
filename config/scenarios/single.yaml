# The single-tractor baseline of the paper's field: RT1 alone works all 12 swaths in adjacent order
# (9-state U-turns over 2.2 m). Paper: 34.5 min.
name: single
description: RT1 alone, adjacent swaths, paper field
mode: single
field: fields/paper.yaml
planner: {order: adjacent, require_turns_inside: false, turn_speed_kmh: 1.9}  # the first U-turn (w = 2.2 m < 2r) reaches 0.7 m beyond the side edge y = 0
tractors: {rt1: tractors/rt1.yaml}
sim: {seed: 1}
