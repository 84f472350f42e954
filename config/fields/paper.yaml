# The paper's simulation field (Zhang & Noguchi 2016, Section 3): 12 swaths of 2.2 m (path width
# with overlap), 100 m rows, two headlands. Map frame: origin at the south-west corner, x along
# the rows, y across; swath 0 at the low-y side. The paper does not give the headland depth: the
# 9-state turn's reference track reaches 6.0 m beyond the row end (lead-in 2 m + r 4 m), so 7 m
# leaves 1 m to spare. Plan it with: tractor_coop_plan config/fields/paper.yaml
field:
  type: rectangle
  row_length: 100.0
  swaths: 12
  swath_width: 2.2
  headland_depth: 7.0
planner:
  order: adjacent        # adjacent | skip (the paper ran both; --order/--skip override)
  skip: 1                # passes skipped per turn when order = skip
  turn_type: auto        # auto: forward turn where w >= 2r, else the reversing 9-state U-turn
  min_turn_radius: 4.0   # m (paper)
  work_speed_kmh: 3.0    # rotary tillage (paper)
  turn_speed_kmh: 1.66   # the adjacent 9-state turn (24.17 m) then lasts 52.4 s (paper: 52.3 s)
  lead_in: 2.0           # m, A->B straight out of the row
  settle: 2.0            # m, straight to F after the last arc
  back_up: 2.0           # m, F->E reverse before re-initialising
  longitudinal_spacing: 12.0  # m, RT2 behind RT1 (paper Eq. 17)
  pass_point_spacing: 0.5     # m
  turn_point_spacing: 0.1     # m
  boundary_margin: 0.0        # m kept between the turn track (rear-axle centre) and the boundary
  require_turns_inside: true
