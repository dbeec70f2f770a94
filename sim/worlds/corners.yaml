# Paper Fig. 12: an indoor environment with many corners and protruding walls.
# Eight inner corners (four chamfered room corners), a recess in the south and in the north
# wall, an outward step in the west wall, and a free-standing wall block near the east wall
# that leaves a 1.0 m corridor (narrower than twice the 0.7 m follow distance): there both
# side sectors see a wall and k runs through 7/8 as in the paper's Fig. 18.
# Start on the west wall, wall on the left: the rule base goes clockwise (f_x > 0).
name: corners
walls:
  - [[0, 1], [1, 0], [4, 0], [4, -0.5], [6.5, -0.5], [6.5, 0], [11, 0], [12, 1], [12, 9], [8, 9], [8, 9.3], [4, 9.3], [4, 9], [1, 9], [-0.5, 7.5], [-0.5, 4.5], [0, 4.5]]
  - [[9.3, 2.5], [11, 2.5], [11, 7], [9.3, 7]]
segments: []
start: {x: 0.45, y: 2.5, heading_deg: 90}
