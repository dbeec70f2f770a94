# Paper Fig. 14: a room with a wall in the middle and an irregular outline (two chamfers).
# The central wall leaves a 1.0 m gap to the east wall, which the robot passes with walls on
# both sides (k = 7).  The paper's robot went counter-clockwise here (f_x < 0, k = 4 most
# frequent), so the start has the east wall on the robot's right.
name: central_wall
walls:
  - [[0, 0], [9, 0], [10, 1.2], [10, 8], [2.5, 8], [0, 6.8]]
  - [[2.5, 3.9], [9, 3.9], [9, 4.1], [2.5, 4.1]]
segments: []
start: {x: 9.55, y: 2.2, heading_deg: 90}
