# A short two-tractor job for the system and fault tests: 2 formation passes (4 swaths of 2.2 m) of
# 40 m, so one cooperative adjacent headland turn (9-state, rectangles, the paper's parameters
# otherwise). About 3.5 minutes of sim time; ROS graph and batch simulator both run it.
name: test_short_pair
description: two tractors, 2 formation passes of 40 m, one adjacent turn (test job)
mode: formation
field: {type: rectangle, row_length: 40.0, swaths: 4, swath_width: 2.2, headland_depth: 7.0}
planner: {order: adjacent, turn_speed_kmh: 1.9}
baseline_planner: {require_turns_inside: false}
tractors: {rt1: tractors/rt1.yaml, rt2: tractors/rt2.yaml}
formation: {set_spacing: 12.0}
cooperation: {safety_model: rectangle, zone_limit_rectangle: 0.5, prediction_horizon: 4.0}
sim: {seed: 5}
