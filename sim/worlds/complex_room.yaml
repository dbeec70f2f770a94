# Paper Fig. 27: the lab room with walls plus furniture-like obstacles: a sofa and a shelf
# standing about 1 m off the walls (narrow passages, k = 7), a table, a seven-sided armchair,
# a free-standing screen (a thin wall), a shallow alcove and a cut-off corner.
# Start on the west wall, wall on the left: clockwise.
name: complex_room
walls:
  - [[0, 0], [10, 0], [10, 7], [9, 8], [5.5, 8], [5.5, 8.25], [3, 8.25], [3, 8], [0, 8]]
  - [[3, 1.1], [6, 1.1], [6, 2], [3, 2]]
  - [[4.5, 4], [6, 4], [6, 5], [4.5, 5]]
  - [[8.5, 3], [9, 3], [9, 5.5], [8.5, 5.5]]
  - [[1.6, 6.2], [2.2, 6.0], [2.8, 6.2], [3.0, 6.8], [2.8, 7.0], [1.6, 7.0], [1.4, 6.8]]
segments:
  - [[6.6, 2.9], [7.4, 3.5]]
start: {x: 0.45, y: 4.0, heading_deg: 90}
