# The seed's Detect Crossing node: one pattern per crossing type.
# Override one value for a run with  --set crossings.patterns.<name>.<section>.<i>.<key>=VALUE
#   e.g. --set crossings.patterns.t_crossing.centre.0.distance=[0.3,0.6]
#
# Angles are degrees in PICO's frame (0 ahead, + left, the Hokuyo sees -135..+135; regions must
# lie inside the laser's field of view). Distances are multiples of the corridor width PICO
# remembered (remember_width), so one file serves 0.8 m and 1.2 m corridors.
#
# Patterns are tried in this order; the first whose `match` rules all hold is the situation.
# Rule kinds (one per rule):
#   minimum: [lo, hi]     some minimum of the averaged scan lies there (distance: [lo, hi] × width)
#   no_minimum: [lo, hi]  none does
#   free: [lo, hi]        >= fraction of the sector's beams read beyond `beyond` × width (an opening)
#   blocked: [lo, hi]     >= fraction read within `within` × width (a wall)
# The crossing TYPE is told by free/blocked sectors (the corner minima of a side opening sit at
# ±135°, the edge of view, in the middle of a crossing); the MOMENTS — at the centre (`centre`,
# or `centre_or`: a second rule list, either suffices), turn complete — by the minima, which
# move fast and precisely.
#
# Geometry in the middle of a crossing of width w (what the rules below encode):
#   wall ahead: its foot is a minimum at 0° and w/2; a wall alongside: at ±90° and w/2;
#   an opening's convex corners: at ±45° (far side, only when ahead is open) and ±135° (near
#   side), both at 0.71 w. After a turn of φ every angle moves by -φ.

defaults:
  corridor_width_m: 1.0        # until PICO has measured a corridor
  free_beyond: 1.0             # × width: a beam reading farther looks into an opening
  blocked_within: 1.0          # × width: a beam reading nearer sees a wall
  fraction: 0.9                # share of a sector's beams that must agree
  minimum_distance: [0.0, 1.2] # × width: the minima a rule considers unless it says otherwise

patterns:
  # The exit: nothing near in a wide cone ahead (finished). First, so a maze's mouth wins.
  # ±55° clears the ends of the gap in the outer wall once PICO is within 0.35 w of its outer
  # face, i.e. in the mouth itself; inside the maze a side wall at w/2 is seen at 55° within
  # 0.61 w and a crossing's far corners at ±45° within 0.71 w, so neither looks like this.
  # In metres, not widths: a room of 4 × 4 m (5.7 m across) or a wide crossing must never look
  # like the outside, whatever the corridors' width.
  - name: open_space
    openings: [ahead, back]
    crossing: false
    match:
      - {free: [-55, 55], beyond_m: 6.5, fraction: 0.98}

  # A room (an open area) seen from just inside its mouth: no far corners where a crossing's
  # would be (at ±27° and 1.1 w from the corridor's end, ±45° and 0.7 w from the centre), no
  # side wall going on (up to ±55°: a corridor's, seen from 1 w before it ends), and nothing
  # near ahead. Drive Safe follows the wall there (Room).
  - name: room
    openings: [ahead, back]
    crossing: false
    match:
      - {free: [15, 55], beyond: 1.6}
      - {free: [-55, -15], beyond: 1.6}
      - {free: [-12, 12], beyond: 1.6}

  - name: corridor
    code: [3, 0, 1, 0]
    openings: [ahead, back]
    crossing: false
    match:
      - free: [-12, 12]
      - blocked: [70, 110]
      - blocked: [-110, -70]
    turn_complete:
      back:  # 180° on the spot: the walls swap sides, the way back is open ahead
        - {minimum: [78, 102], distance: [0.25, 0.75]}
        - {minimum: [-102, -78], distance: [0.25, 0.75]}
        - free: [-10, 10]

  - name: dead_end
    code: [3, 0, 0, 0]
    openings: [back]
    match:
      # the whole front, not only straight ahead: a corridor that narrows to one side (a
      # 1.6 m one going on as 0.7 m) has its end wall ahead too, but its way on ahead-aside
      - blocked: [-80, 80]
      - blocked: [70, 110]
      - blocked: [-110, -70]
    centre:  # the end wall at half a width ahead
      - {minimum: [-10, 10], distance: [0.3, 0.56]}
    turn_complete:
      back:  # the side walls swap sides, the way back is open ahead
        - {minimum: [78, 102], distance: [0.25, 0.75]}
        - {minimum: [-102, -78], distance: [0.25, 0.75]}
        - free: [-10, 10]

  - name: t_crossing
    code: [3, 1, 0, 1]
    openings: [right, left, back]
    match:  # (side sectors ±10°: a branch narrower than the stem still reads open there)
      - blocked: [-12, 12]
      - free: [80, 100]
      - free: [-100, -80]
    centre:  # the seed's picture: the wall ahead at w/2
      - {minimum: [-10, 10], distance: [0.3, 0.56]}
    # or nearer still: branches narrower than the stem (w is the stem's) have their middle
    # nearer the wall ahead than w/2 (a 0.7 m branch off a 1.4 m stem: 0.25 w)
    centre_or:
      - {minimum: [-10, 10], distance: [0.2, 0.3]}
    turn_complete:
      left:   # the former wall ahead now on the right, the near-left corner now ahead-left
        - {minimum: [-102, -78], distance: [0.3, 0.7]}
        - {minimum: [33, 57], distance: [0.5, 1.0]}
      right:
        - {minimum: [78, 102], distance: [0.3, 0.7]}
        - {minimum: [-57, -33], distance: [0.5, 1.0]}
      back:   # the two near corners now ahead, the way back open
        - {minimum: [33, 57], distance: [0.5, 1.0]}
        - {minimum: [-57, -33], distance: [0.5, 1.0]}
        - free: [-10, 10]

  - name: left_corner
    code: [3, 0, 0, 1]
    openings: [left, back]
    match:
      - blocked: [-12, 12]
      - free: [70, 110]
      - blocked: [-110, -70]
    centre:
      - {minimum: [-10, 10], distance: [0.3, 0.56]}
    centre_or:  # a branch narrower than the stem (see t_crossing)
      - {minimum: [-10, 10], distance: [0.2, 0.3]}
    turn_complete:
      left:
        - {minimum: [-102, -78], distance: [0.3, 0.7]}
        - {minimum: [33, 57], distance: [0.5, 1.0]}
      back:
        - {minimum: [78, 102], distance: [0.3, 0.7]}
        - {minimum: [-57, -33], distance: [0.5, 1.0]}
        - free: [-10, 10]

  - name: right_corner
    code: [3, 1, 0, 0]
    openings: [right, back]
    match:
      - blocked: [-12, 12]
      - blocked: [70, 110]
      - free: [-110, -70]
    centre:
      - {minimum: [-10, 10], distance: [0.3, 0.56]}
    centre_or:  # a branch narrower than the stem (see t_crossing)
      - {minimum: [-10, 10], distance: [0.2, 0.3]}
    turn_complete:
      right:
        - {minimum: [78, 102], distance: [0.3, 0.7]}
        - {minimum: [-57, -33], distance: [0.5, 1.0]}
      back:
        - {minimum: [-102, -78], distance: [0.3, 0.7]}
        - {minimum: [33, 57], distance: [0.5, 1.0]}
        - free: [-10, 10]

  - name: left_straight
    code: [3, 0, 1, 1]
    openings: [ahead, left, back]
    match:
      - free: [-12, 12]
      - free: [70, 110]
      - blocked: [-110, -70]
    # The far corner of the left opening has swung round to 45°. The smoothing window (~20° at
    # that range) drags the minimum of a thick wall's corner post ~5° towards the wall behind
    # it: from 41° on the centre came ~0.1 m early and PICO left the turn 0.1 m off the new
    # path's middle (beside the post: Safety, phantom crossings). From 44°: a thin wall's corner
    # (no such drag) still reads it at the centre itself.
    centre:
      - {minimum: [44, 65], distance: [0.5, 1.0]}
    # or its near corner is about to leave the usable view (±130°: the body beams are masked;
    # minima lie within edge_margin_deg of it, ≤ 128°) — an opening into an open room has no
    # far corner. Not nearer than 0.62 w: on the axis the near corner at 128° lies at 0.6 w,
    # ~0.1 m before the centre; 0.62 w keeps it for PICO nearer the far side (a room's mouth).
    centre_or:
      - {minimum: [127, 130], distance: [0.62, 0.8]}
    turn_complete:
      left:   # both corners of the way ahead-and-back now at ±45° (a T seen from its stem)
        - {minimum: [33, 57], distance: [0.5, 1.0]}
        - {minimum: [-57, -33], distance: [0.5, 1.0]}
      back:
        - {minimum: [78, 102], distance: [0.3, 0.7]}
        - {minimum: [-57, -33], distance: [0.5, 1.0]}
        - free: [-10, 10]

  - name: right_straight
    code: [3, 1, 1, 0]
    openings: [right, ahead, back]
    match:
      - free: [-12, 12]
      - blocked: [70, 110]
      - free: [-110, -70]
    centre:  # (see left_straight)
      - {minimum: [-65, -44], distance: [0.5, 1.0]}
    centre_or:
      - {minimum: [-130, -127], distance: [0.62, 0.8]}
    turn_complete:
      right:
        - {minimum: [33, 57], distance: [0.5, 1.0]}
        - {minimum: [-57, -33], distance: [0.5, 1.0]}
      back:
        - {minimum: [-102, -78], distance: [0.3, 0.7]}
        - {minimum: [33, 57], distance: [0.5, 1.0]}
        - free: [-10, 10]

  - name: four_way
    code: [3, 1, 1, 1]
    openings: [right, ahead, left, back]
    match:
      - free: [-12, 12]
      - free: [70, 110]
      - free: [-110, -70]
    centre:  # both far corners at 45° (a post's reads wider: see left_straight)
      - {minimum: [44, 65], distance: [0.5, 1.0]}
      - {minimum: [-65, -44], distance: [0.5, 1.0]}
    turn_complete:
      # The view after any turn looks like the view before it: the turn_complete condition
      # only accepts these once odometry says most of the turn is done.
      left: &four_way_after_turn
        - {minimum: [33, 57], distance: [0.5, 1.0]}
        - {minimum: [-57, -33], distance: [0.5, 1.0]}
      right: *four_way_after_turn
      back:
        - {minimum: [33, 57], distance: [0.5, 1.0]}
        - {minimum: [-57, -33], distance: [0.5, 1.0]}
        - free: [-10, 10]
