# Zhang & Noguchi (2016)'s simulation figures that we reproduce, with the tolerances we hold them to.
# Read by scripts/reproduce (tractor_coop_systest.reproduce: docs/reproduction.md, the table of the
# paper's figures next to ours) and by core_sim_test's Reproduction.* (they assert the same).
# Units are in the key names.

# Table 1: mean wait per headland turn. The skip1 / skip2 rows are the two kinds of turn of the
# paper's one skip run (turns over 1 and over 2 paths).
table1_wait_per_turn_s:
  adjacent_rectangle: {rt1: 25.5, rt2: 24.4}
  skip1: {rt1: 17.6, rt2: 16.2}
  skip2: {rt1: 12.4, rt2: 11.2}
  adjacent_circle: {rt1: 40.8, rt2: 38.3}
rt1_adjacent_turn_time_s: 52.3  # driving, holds excluded
work_time_min:
  pair_adjacent_rectangle: 19.8
  single_adjacent: 34.5
  pair_spacing34: 17.23
# Efficiency improvement E_w = T_one / T_fleet - 1; at 34 m spacing the paper gives only the work
# times (34.5 / 17.23 - 1, about 100 %).
efficiency_improvement_pct:
  adjacent_rectangle: 74.2
  field500: 92.5
min_antenna_distance_m:
  adjacent_circle: 6.6
  adjacent_rectangle: 5.18
  skip_turns_over_1_path: 5.2
  skip_turns_over_2_paths: 7.8
min_zone_distance_m:
  adjacent_rectangle: 0.76
  skip_turns_over_1_path: 0.76
  skip_turns_over_2_paths: 1.62
tolerance:
  wait_rel: 0.25           # waits within 25 % of Table 1
  work_time_rel: 0.25      # work times within the same 25 % (not a stated target)
  efficiency_pp: 5         # E_w within 5 percentage points
