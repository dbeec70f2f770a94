# Paper Fig. 13: irregular, non-orthogonal walls (no corner is a right angle), ten corners,
# two of which jut into the room (at (5.5, 7.2) and (0.4, 3)).
# Start on the south wall, wall on the left: clockwise.
name: irregular
walls:
  - [[0, 0], [4, -0.8], [9, 0.3], [10.5, 3], [9.8, 6.5], [7, 8], [5.5, 7.2], [2.5, 8.3], [-0.5, 6], [0.4, 3]]
segments: []
start: {x: 2.0, y: 0.0, heading_deg: 169}
