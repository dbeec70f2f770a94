# Paper Fig. 25: the simple, emptied lab room of the real-robot test (one corner cut off by a
# built-in cabinet).  Start on the west wall, wall on the left: clockwise.
name: simple_room
walls:
  - [[0, 0], [8, 0], [8, 5], [7, 6], [0, 6]]
segments: []
start: {x: 0.45, y: 2.0, heading_deg: 90}
