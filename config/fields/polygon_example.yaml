# A convex five-sided field beyond the paper's rectangle: rows run at 0.35 rad (20 deg) to map x,
# along its long south-east edge; its ends are cut at 65-77 deg to the rows, so rows end on slanted
# lines, staggered by up to about 1 m per swath. Swaths are clipped to the polygon and the
# headland (depth measured along the rows) is taken off both ends of every row. Vertices in the
# map frame, metres, either winding; origin at the south corner. They are the row-frame
# pentagon (0,0) (110,0) (116,13) (112,26.8) (6,26.8) turned by 0.35 rad, written to 1e-10 m so
# the long edges stay parallel to the rows (a tilted edge shortens the row beside it).
field:
  type: polygon
  row_direction: 0.35   # rad from map +x
  swath_width: 2.2
  headland_depth: 10.0  # the slanted ends need 9.4 m for the skip-1 formation turns (6 m on a rectangle)
  vertices:
    - {x: 0.0000000000, y: 0.0000000000}
    - {x: 103.3309984132, y: 37.7187588201}
    - {x: 104.5095631934, y: 51.9879909318}
    - {x: 96.0200825991, y: 63.5797431393}
    - {x: -3.5534249627, y: 27.2325755490}
planner:
  order: skip
  skip: 1
  turn_type: auto
  min_turn_radius: 4.0
  work_speed_kmh: 3.0
  turn_speed_kmh: 1.66
  longitudinal_spacing: 12.0
