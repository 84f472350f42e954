# A short single-tractor job for the navigator/ECU rostests: one 40 m pass, the reversing 9-state
# U-turn to the adjacent swath (w = 2.2 m < 2r), the next pass. About 3 minutes of sim time.
name: test_short_single
description: RT1 alone, 2 swaths of 40 m (test job)
mode: single
field: {type: rectangle, row_length: 40.0, swaths: 2, swath_width: 2.2, headland_depth: 7.0}
planner: {order: adjacent, require_turns_inside: false}
tractors: {rt1: tractors/rt1.yaml}
sim: {seed: 3}
