# yaml-language-server: $schema=schema.json
#
# spec/five_sector.yaml as `wallspec tune` left it: the rows marked `# tuned:` differ from the
# paper's tables mapped onto five sectors, each with its old value and the candidate that
# changed it. Found by
#   wallspec tune spec/five_sector.yaml --rooms 100 --holdout-rooms 200 --seed 0 --time 2700
# (training rooms 0-99, lidar sigma 1 cm + 1 % dropouts, 600 s a room); 244 candidates, all proved.
# Training rooms: 64/100 strict laps against the paper's 42/100; 200 held-out rooms (seed
# 1000000): 141/200 against 86/200. See the README's "Tuning the rule base" and
# docs/tune/five_sector/. Not generated: edit it as any spec (five_sector.yaml is the generated one).
#
# What five_sector.yaml is: the paper's rule base on five lidar sectors. Its left sector is split
# at 70 deg into front_left and left, its right sector at -70 deg into front_right and right.
# Every combination of the five booleans is a state s, which maps to the paper state P(s) given
# by front3 = front, left3 = front_left OR left, right3 = front_right OR right; each state's
# comment names P(s), each row's P(k), the comment above `columns` lists P(k1) per column.
# State names are the paper state's name, suffixed for a blocked side by the sectors that see
# it: fl = front_left, l = left, fr = front_right, r = right.

meta:
  name: wallfollow5
  c_prefix: wf5
  title: Wall following combined with the historical motion state (five sectors)
  source: >-
    Jiang L., Zhang Y.-F., Zhu J.-Y., Lei B., Wang H., Gao X.-M. Research on efficient algorithm of
    robot along the wall combined with historical motion state. Acta Automatica Sinica, 2020, 46(6):
    1166-1177. DOI 10.16383/j.aas.c190365
    Derived from spec/wall_following.yaml by scripts/derive_sectors.py.

# Half-open arcs [from, to) in degrees counter-clockwise from the heading; from > to wraps
# through 180. The paper spec's left [25, 180) = front_left + left, right [-180, -25) = right +
# front_right; the five cover the circle and never overlap.
sensing:
  threshold_m: 0.7
  sensors:
    - {name: front, from_deg: -25, to_deg: 25}
    - {name: front_left, from_deg: 25, to_deg: 70}
    - {name: left, from_deg: 70, to_deg: 180}
    - {name: right, from_deg: -180, to_deg: -70}
    - {name: front_right, from_deg: -70, to_deg: -25}
  beams:
    no_return: clear
    invalid: ignore
    empty_sector: blocked

# Each state s; the comment is its paper state P(s).
states:
  1: {name: clear, when: {front: false, front_left: false, left: false, right: false, front_right: false}}               # P = 1 clear
  2: {name: left_wall_l, when: {front: false, front_left: false, left: true, right: false, front_right: false}}         # P = 2 left_wall
  3: {name: left_wall_fl, when: {front: false, front_left: true, left: false, right: false, front_right: false}}        # P = 2 left_wall
  4: {name: left_wall_fl_l, when: {front: false, front_left: true, left: true, right: false, front_right: false}}      # P = 2 left_wall
  5: {name: front_wall, when: {front: true, front_left: false, left: false, right: false, front_right: false}}          # P = 3 front_wall
  6: {name: right_wall_r, when: {front: false, front_left: false, left: false, right: true, front_right: false}}        # P = 4 right_wall
  7: {name: right_wall_fr, when: {front: false, front_left: false, left: false, right: false, front_right: true}}       # P = 4 right_wall
  8: {name: right_wall_fr_r, when: {front: false, front_left: false, left: false, right: true, front_right: true}}     # P = 4 right_wall
  9: {name: left_front_l, when: {front: true, front_left: false, left: true, right: false, front_right: false}}        # P = 5 left_front
  10: {name: left_front_fl, when: {front: true, front_left: true, left: false, right: false, front_right: false}}       # P = 5 left_front
  11: {name: left_front_fl_l, when: {front: true, front_left: true, left: true, right: false, front_right: false}}     # P = 5 left_front
  12: {name: right_front_r, when: {front: true, front_left: false, left: false, right: true, front_right: false}}       # P = 6 right_front
  13: {name: right_front_fr, when: {front: true, front_left: false, left: false, right: false, front_right: true}}      # P = 6 right_front
  14: {name: right_front_fr_r, when: {front: true, front_left: false, left: false, right: true, front_right: true}}    # P = 6 right_front
  15: {name: corridor_l_r, when: {front: false, front_left: false, left: true, right: true, front_right: false}}        # P = 7 corridor
  16: {name: corridor_l_fr, when: {front: false, front_left: false, left: true, right: false, front_right: true}}       # P = 7 corridor
  17: {name: corridor_l_fr_r, when: {front: false, front_left: false, left: true, right: true, front_right: true}}     # P = 7 corridor
  18: {name: corridor_fl_r, when: {front: false, front_left: true, left: false, right: true, front_right: false}}       # P = 7 corridor
  19: {name: corridor_fl_fr, when: {front: false, front_left: true, left: false, right: false, front_right: true}}      # P = 7 corridor
  20: {name: corridor_fl_fr_r, when: {front: false, front_left: true, left: false, right: true, front_right: true}}    # P = 7 corridor
  21: {name: corridor_fl_l_r, when: {front: false, front_left: true, left: true, right: true, front_right: false}}     # P = 7 corridor
  22: {name: corridor_fl_l_fr, when: {front: false, front_left: true, left: true, right: false, front_right: true}}    # P = 7 corridor
  23: {name: corridor_fl_l_fr_r, when: {front: false, front_left: true, left: true, right: true, front_right: true}}  # P = 7 corridor
  24: {name: dead_end_l_r, when: {front: true, front_left: false, left: true, right: true, front_right: false}}        # P = 8 dead_end
  25: {name: dead_end_l_fr, when: {front: true, front_left: false, left: true, right: false, front_right: true}}       # P = 8 dead_end
  26: {name: dead_end_l_fr_r, when: {front: true, front_left: false, left: true, right: true, front_right: true}}     # P = 8 dead_end
  27: {name: dead_end_fl_r, when: {front: true, front_left: true, left: false, right: true, front_right: false}}       # P = 8 dead_end
  28: {name: dead_end_fl_fr, when: {front: true, front_left: true, left: false, right: false, front_right: true}}      # P = 8 dead_end
  29: {name: dead_end_fl_fr_r, when: {front: true, front_left: true, left: false, right: true, front_right: true}}    # P = 8 dead_end
  30: {name: dead_end_fl_l_r, when: {front: true, front_left: true, left: true, right: true, front_right: false}}     # P = 8 dead_end
  31: {name: dead_end_fl_l_fr, when: {front: true, front_left: true, left: true, right: false, front_right: true}}    # P = 8 dead_end
  32: {name: dead_end_fl_l_fr_r, when: {front: true, front_left: true, left: true, right: true, front_right: true}}  # P = 8 dead_end

actions:
  forward: {code: 0, v_mps: 0.2, omega_radps: 0}
  right: {code: -1, v_mps: 0, omega_radps: -0.3}
  left: {code: -2, v_mps: 0, omega_radps: 0.3}
  stop: {code: 1, v_mps: 0, omega_radps: 0}

# Table 1: rows k, columns k1; cell (k, k1) is the paper's cell (P(k), P(k1)).
table:
  # P(k1): 1, 2, 2, 2, 3, 4, 4, 4, 5, 5, 5, 6, 6, 6, 7, 7, 7, 7, 7, 7, 7, 7, 7, 8, 8, 8, 8, 8, 8, 8, 8, 8
  columns: [1, 2, 3, 4, 5, 6, 7, 8, 9, 10, 11, 12, 13, 14, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32]
  rows:
    1: [forward, left, left, left, fx, right, right, right, left, left, left, right, right, right, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx]                                                                                                                                                         # P(k) = 1
    2: [forward, left, forward, left, forward, right, right, right, forward, forward, right, right, right, right, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx]                                                                                                                                          # P(k) = 2; tuned: k1=2 was forward (candidate 108: training laps 46 -> 57 of 100, mean lap time 167.7 s -> 208.4 s); k1=4 was forward (candidate 112: training laps 57 -> 59 of 100, mean lap time 208.4 s -> 215.6 s); k1=11 was forward (candidate 112: training laps 57 -> 59 of 100, mean lap time 208.4 s -> 215.6 s)
    3: [forward, forward, forward, right, forward, right, right, right, forward, forward, forward, right, right, right, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx]                                                                                                                                    # P(k) = 2; tuned: k1=4 was forward (candidate 190: training laps 64 -> 64 of 100, mean lap time 230.8 s -> 230.3 s)
    4: [forward, left, right, forward, forward, right, right, right, forward, forward, right, right, right, right, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx]                                                                                                                                         # P(k) = 2; tuned: k1=2 was forward (candidate 141: training laps 59 -> 60 of 100, mean lap time 222.3 s -> 224.1 s); k1=3 was forward (candidate 3: training laps 43 -> 44 of 100, mean lap time 163.3 s -> 164.2 s); k1=11 was forward (candidate 179: training laps 63 -> 64 of 100, mean lap time 231.8 s -> 231.6 s)
    5: [fx, right, left, left, fx, left, right, right, left, right, left, right, left, right, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx]                                                                                                                                                              # P(k) = 3; tuned: k1=2 was left (candidate 73: training laps 45 -> 45 of 100, mean lap time 166.7 s -> 166.7 s); k1=6 was right (candidate 73: training laps 45 -> 45 of 100, mean lap time 166.7 s -> 166.7 s); k1=10 was left (candidate 78: training laps 45 -> 45 of 100, mean lap time 166.7 s -> 165.8 s); k1=13 was right (candidate 78: training laps 45 -> 45 of 100, mean lap time 166.7 s -> 165.8 s)
    6: [forward, left, left, left, forward, right, forward, right, left, left, left, forward, forward, left, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx]                                                                                                                                               # P(k) = 4; tuned: k1=6 was forward (candidate 108: training laps 46 -> 57 of 100, mean lap time 167.7 s -> 208.4 s); k1=8 was forward (candidate 112: training laps 57 -> 59 of 100, mean lap time 208.4 s -> 215.6 s); k1=14 was forward (candidate 112: training laps 57 -> 59 of 100, mean lap time 208.4 s -> 215.6 s)
    7: [forward, left, left, left, forward, forward, forward, left, left, left, left, forward, forward, forward, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx]                                                                                                                                           # P(k) = 4; tuned: k1=8 was forward (candidate 190: training laps 64 -> 64 of 100, mean lap time 230.8 s -> 230.3 s)
    8: [forward, left, left, left, forward, right, left, forward, left, left, left, forward, forward, left, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx]                                                                                                                                                # P(k) = 4; tuned: k1=6 was forward (candidate 141: training laps 59 -> 60 of 100, mean lap time 222.3 s -> 224.1 s); k1=7 was forward (candidate 3: training laps 43 -> 44 of 100, mean lap time 163.3 s -> 164.2 s); k1=14 was forward (candidate 179: training laps 63 -> 64 of 100, mean lap time 231.8 s -> 231.6 s)
    9: [right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, left, right, right, right, right, right, right, right]                                                                                                # P(k) = 5; tuned: k1=25 was right (candidate 139: training laps 61 -> 59 of 100, mean lap time 223.1 s -> 222.3 s)
    10: [right, left, right, right, left, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right]                                                                                                 # P(k) = 5; tuned: k1=2 was right (candidate 39: training laps 45 -> 46 of 100, mean lap time 164.9 s -> 167.0 s); k1=5 was right (candidate 72: training laps 46 -> 45 of 100, mean lap time 167.0 s -> 166.7 s)
    11: [right, left, right, left, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, left, right, right, right, right, right, left, right, right, left, right, left]                                                                                                     # P(k) = 5; tuned: k1=2 was right (candidate 154: training laps 61 -> 62 of 100, mean lap time 224.8 s -> 230.4 s); k1=4 was right (candidate 117: training laps 60 -> 61 of 100, mean lap time 215.8 s -> 223.1 s); k1=21 was right (candidate 97: training laps 46 -> 46 of 100, mean lap time 168.2 s -> 167.7 s); k1=27 was right (candidate 33: training laps 45 -> 45 of 100, mean lap time 164.9 s -> 164.9 s); k1=30 was right (candidate 9: training laps 44 -> 45 of 100, mean lap time 164.2 s -> 165.3 s); k1=32 was right (candidate 48: training laps 46 -> 46 of 100, mean lap time 167.0 s -> 167.0 s)
    12: [left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, right, left, left, left, left, left]                                                                                                                             # P(k) = 6; tuned: k1=27 was left (candidate 139: training laps 61 -> 59 of 100, mean lap time 223.1 s -> 222.3 s)
    13: [left, left, left, left, right, right, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left]                                                                                                                            # P(k) = 6; tuned: k1=5 was left (candidate 72: training laps 46 -> 45 of 100, mean lap time 167.0 s -> 166.7 s); k1=6 was left (candidate 39: training laps 45 -> 46 of 100, mean lap time 164.9 s -> 167.0 s)
    14: [left, left, left, left, left, right, left, right, left, left, left, left, left, left, left, left, right, left, left, left, left, left, left, left, right, right, left, left, left, left, left, right]                                                                                                                        # P(k) = 6; tuned: k1=6 was left (candidate 154: training laps 61 -> 62 of 100, mean lap time 224.8 s -> 230.4 s); k1=8 was left (candidate 117: training laps 60 -> 61 of 100, mean lap time 215.8 s -> 223.1 s); k1=17 was left (candidate 97: training laps 46 -> 46 of 100, mean lap time 168.2 s -> 167.7 s); k1=25 was left (candidate 33: training laps 45 -> 45 of 100, mean lap time 164.9 s -> 164.9 s); k1=26 was left (candidate 9: training laps 44 -> 45 of 100, mean lap time 164.2 s -> 165.3 s); k1=32 was left (candidate 48: training laps 46 -> 46 of 100, mean lap time 167.0 s -> 167.0 s)
    15: [forward, right, forward, right, forward, left, forward, left, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward]                                           # P(k) = 7; tuned: k1=2 was forward (candidate 156: training laps 62 -> 63 of 100, mean lap time 229.4 s -> 231.9 s); k1=4 was forward (candidate 168: training laps 63 -> 63 of 100, mean lap time 231.9 s -> 231.8 s); k1=6 was forward (candidate 156: training laps 62 -> 63 of 100, mean lap time 229.4 s -> 231.9 s); k1=8 was forward (candidate 168: training laps 63 -> 63 of 100, mean lap time 231.9 s -> 231.8 s)
    16: [forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward]                                 # P(k) = 7
    17: [forward, forward, forward, forward, forward, forward, left, right, forward, forward, forward, forward, forward, forward, forward, forward, left, forward, forward, forward, forward, forward, right, forward, forward, forward, forward, forward, forward, forward, forward, forward]                                           # P(k) = 7; tuned: k1=7 was forward (candidate 40: training laps 46 -> 46 of 100, mean lap time 167.0 s -> 167.0 s); k1=8 was forward (candidate 116: training laps 59 -> 60 of 100, mean lap time 215.6 s -> 215.8 s); k1=17 was forward (candidate 154: training laps 61 -> 62 of 100, mean lap time 224.8 s -> 230.4 s); k1=23 was forward (candidate 139: training laps 61 -> 59 of 100, mean lap time 223.1 s -> 222.3 s)
    18: [forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward]                                 # P(k) = 7
    19: [forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward]                                 # P(k) = 7
    20: [forward, forward, forward, forward, forward, forward, forward, right, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward]                                   # P(k) = 7; tuned: k1=8 was forward (candidate 88: training laps 45 -> 46 of 100, mean lap time 165.8 s -> 168.2 s)
    21: [forward, forward, right, left, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, right, forward, left, forward, forward, forward, forward, forward, forward, forward, forward, forward]                                           # P(k) = 7; tuned: k1=3 was forward (candidate 40: training laps 46 -> 46 of 100, mean lap time 167.0 s -> 167.0 s); k1=4 was forward (candidate 116: training laps 59 -> 60 of 100, mean lap time 215.6 s -> 215.8 s); k1=21 was forward (candidate 154: training laps 61 -> 62 of 100, mean lap time 224.8 s -> 230.4 s); k1=23 was forward (candidate 139: training laps 61 -> 59 of 100, mean lap time 223.1 s -> 222.3 s)
    22: [forward, forward, forward, left, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward]                                    # P(k) = 7; tuned: k1=4 was forward (candidate 88: training laps 45 -> 46 of 100, mean lap time 165.8 s -> 168.2 s)
    23: [forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, left, forward, right, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward]                                      # P(k) = 7; tuned: k1=20 was forward (candidate 9: training laps 44 -> 45 of 100, mean lap time 164.2 s -> 165.3 s); k1=22 was forward (candidate 9: training laps 44 -> 45 of 100, mean lap time 164.2 s -> 165.3 s)
    24: [fx, right, right, right, fx, left, left, left, left, right, right, right, left, left, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx]                                                                                                                                                              # P(k) = 8; tuned: k1=9 was right (candidate 139: training laps 61 -> 59 of 100, mean lap time 223.1 s -> 222.3 s); k1=12 was left (candidate 139: training laps 61 -> 59 of 100, mean lap time 223.1 s -> 222.3 s)
    25: [fx, right, right, right, fx, left, left, left, left, right, right, left, left, left, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx]                                                                                                                                                               # P(k) = 8; tuned: k1=9 was right (candidate 117: training laps 60 -> 61 of 100, mean lap time 215.8 s -> 223.1 s)
    26: [fx, right, right, right, fx, left, left, left, right, right, right, left, left, left, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx]                                                                                                                                                              # P(k) = 8
    27: [fx, right, right, right, fx, left, left, left, right, right, right, right, left, left, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx]                                                                                                                                                             # P(k) = 8; tuned: k1=12 was left (candidate 117: training laps 60 -> 61 of 100, mean lap time 215.8 s -> 223.1 s)
    28: [fx, right, right, right, fx, left, left, left, right, right, right, left, left, left, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx]                                                                                                                                                              # P(k) = 8
    29: [fx, right, right, right, fx, left, left, right, right, right, right, left, left, right, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx]                                                                                                                                                            # P(k) = 8; tuned: k1=8 was left (candidate 192: training laps 64 -> 64 of 100, mean lap time 230.3 s -> 230.2 s); k1=14 was left (candidate 59: training laps 46 -> 46 of 100, mean lap time 167.0 s -> 167.0 s)
    30: [fx, right, right, right, fx, left, left, left, right, right, right, left, left, left, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx]                                                                                                                                                              # P(k) = 8
    31: [fx, right, right, left, fx, left, left, left, right, right, left, left, left, left, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx]                                                                                                                                                                # P(k) = 8; tuned: k1=4 was right (candidate 192: training laps 64 -> 64 of 100, mean lap time 230.3 s -> 230.2 s); k1=11 was right (candidate 59: training laps 46 -> 46 of 100, mean lap time 167.0 s -> 167.0 s)
    32: [fx, right, right, right, fx, left, left, left, right, right, right, left, left, left, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx]                                                                                                                                                              # P(k) = 8

# Tables 2 and 3: cell (k, k1) is the paper's tie-break (P(k), P(k1)); `~` where Table 1 decides.
tiebreak:
  cw:
    # P(k1): 1, 3, 7, 7, 7, 7, 7, 7, 7, 7, 7, 8, 8, 8, 8, 8, 8, 8, 8, 8
    columns: [1, 5, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32]
    rows:
      1: [~, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left]                                                                                 # P(k) = 1
      2: [~, ~, left, forward, forward, forward, forward, forward, right, left, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward]                                         # P(k) = 2; tuned: k1=15 cw was forward (candidate 139: training laps 61 -> 59 of 100, mean lap time 223.1 s -> 222.3 s); k1=21 cw was forward (candidate 180: training laps 64 -> 64 of 100, mean lap time 231.6 s -> 230.8 s); k1=22 cw was forward (candidate 117: training laps 60 -> 61 of 100, mean lap time 215.8 s -> 223.1 s)
      3: [~, ~, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward]                                 # P(k) = 2
      4: [~, ~, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward]                                 # P(k) = 2
      5: [left, right, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left]                                                                             # P(k) = 3; tuned: k1=1 cw was right (candidate 88: training laps 45 -> 46 of 100, mean lap time 165.8 s -> 168.2 s)
      6: [~, ~, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left]                                                                                    # P(k) = 4
      7: [~, ~, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left]                                                                                    # P(k) = 4
      8: [~, ~, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left]                                                                                    # P(k) = 4
      24: [right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right]                                                           # P(k) = 8
      25: [right, right, right, right, right, right, right, right, right, left, right, right, right, right, right, right, right, right, right, right]                                                            # P(k) = 8; tuned: k1=22 cw was right (candidate 189: training laps 64 -> 64 of 100, mean lap time 230.8 s -> 230.8 s)
      26: [right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right]                                                           # P(k) = 8
      27: [right, right, right, right, right, right, right, right, right, right, right, right, right, right, left, right, right, right, right, right]                                                            # P(k) = 8; tuned: k1=27 cw was right (candidate 14: training laps 45 -> 45 of 100, mean lap time 165.3 s -> 165.3 s)
      28: [right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right]                                                           # P(k) = 8
      29: [right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right]                                                           # P(k) = 8
      30: [right, right, left, right, right, right, right, right, left, right, right, right, right, right, right, right, right, right, right, left]                                                              # P(k) = 8; tuned: k1=15 cw was right (candidate 185: training laps 64 -> 64 of 100, mean lap time 230.8 s -> 230.8 s); k1=21 cw was right (candidate 72: training laps 46 -> 45 of 100, mean lap time 167.0 s -> 166.7 s); k1=32 cw was right (candidate 3: training laps 43 -> 44 of 100, mean lap time 163.3 s -> 164.2 s)
      31: [right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right]                                                           # P(k) = 8
      32: [right, right, right, right, left, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right]                                                            # P(k) = 8; tuned: k1=17 cw was right (candidate 126: training laps 61 -> 61 of 100, mean lap time 223.1 s -> 223.1 s)
  ccw:
    # P(k1): 1, 3, 7, 7, 7, 7, 7, 7, 7, 7, 7, 8, 8, 8, 8, 8, 8, 8, 8, 8
    columns: [1, 5, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32]
    rows:
      1: [~, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right]                                                               # P(k) = 1
      2: [~, ~, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right]                                                                   # P(k) = 2
      3: [~, ~, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right]                                                                   # P(k) = 2
      4: [~, ~, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right]                                                                   # P(k) = 2
      5: [right, left, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right]                                                            # P(k) = 3; tuned: k1=1 ccw was left (candidate 88: training laps 45 -> 46 of 100, mean lap time 165.8 s -> 168.2 s)
      6: [~, ~, right, forward, left, forward, forward, right, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward]                                        # P(k) = 4; tuned: k1=15 ccw was forward (candidate 139: training laps 61 -> 59 of 100, mean lap time 223.1 s -> 222.3 s); k1=17 ccw was forward (candidate 180: training laps 64 -> 64 of 100, mean lap time 231.6 s -> 230.8 s); k1=20 ccw was forward (candidate 117: training laps 60 -> 61 of 100, mean lap time 215.8 s -> 223.1 s)
      7: [~, ~, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward]                                 # P(k) = 4
      8: [~, ~, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward]                                 # P(k) = 4
      24: [left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left]                                                                              # P(k) = 8
      25: [left, left, left, left, left, left, left, left, left, left, left, left, right, left, left, left, left, left, left, left]                                                                             # P(k) = 8; tuned: k1=25 ccw was left (candidate 14: training laps 45 -> 45 of 100, mean lap time 165.3 s -> 165.3 s)
      26: [left, left, right, left, right, left, left, left, left, left, left, left, left, left, left, left, left, left, left, right]                                                                           # P(k) = 8; tuned: k1=15 ccw was left (candidate 185: training laps 64 -> 64 of 100, mean lap time 230.8 s -> 230.8 s); k1=17 ccw was left (candidate 72: training laps 46 -> 45 of 100, mean lap time 167.0 s -> 166.7 s); k1=32 ccw was left (candidate 3: training laps 43 -> 44 of 100, mean lap time 163.3 s -> 164.2 s)
      27: [left, left, left, left, left, left, left, right, left, left, left, left, left, left, left, left, left, left, left, left]                                                                             # P(k) = 8; tuned: k1=20 ccw was left (candidate 189: training laps 64 -> 64 of 100, mean lap time 230.8 s -> 230.8 s)
      28: [left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left]                                                                              # P(k) = 8
      29: [left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left]                                                                              # P(k) = 8
      30: [left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left]                                                                              # P(k) = 8
      31: [left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left]                                                                              # P(k) = 8
      32: [left, left, left, left, left, left, left, left, right, left, left, left, left, left, left, left, left, left, left, left]                                                                             # P(k) = 8

# The paper counts +1 when k1 is in [2] and -1 when k1 is in [4];
# here for every state that maps to one of those.; tuned: k1=21 ccw was left (candidate 126: training laps 61 -> 61 of 100, mean lap time 223.1 s -> 223.1 s)
counter:
  width_bits: 8
  saturate: true
  increment_when_k1: [2, 3, 4]
  decrement_when_k1: [6, 7, 8]
  clockwise_when_at_least: 0

initial:
  k1: 1
  fx: 0

invalid_input:
  action: stop
  history: keep

# The paper spec's motion law, unchanged: each side is the union of its paper sector's parts.
motion:
  follow_action: forward
  follow_distance_m: 0.7
  engage_below_m: 1.5
  centre_below_m: 1.4
  gain_distance: 1.25
  gain_bearing: 1
  omega_max_radps: 0.3
  sides:  # the followed wall is sought in the union of the paper side's parts, as before
    cw: {sensor: left, also: [front_left], bearing_deg: 90}
    ccw: {sensor: right, also: [front_right], bearing_deg: -90}

properties:
  invariants:
    - name: no_forward_into_front_obstacle
      doc: "Never drive forward when the front sector is blocked (forward is the only motion that can collide)."
      when: {front: true}
      forbid: [forward]
  mirror:
    sensors: {front: front, front_left: front_right, left: right, right: left, front_right: front_left}
    actions: {forward: forward, left: right, right: left, stop: stop}

# The paper's narrated decisions, each on the representative states of its paper (k, k1).
examples:
  - {ref: "§1.3 Fig. 3 (paper k=2, k1=1)", k: 2, k1: 1, action: forward}
  - {ref: "§1.3 Fig. 4 (paper k=2, k1=2)", k: 2, k1: 2, action: forward, contradicts: "wallspec tune changed this entry to left for a better lap rate; the tables are authoritative"}
  - {ref: "§1.3 Fig. 5 (paper k=2, k1=3)", k: 2, k1: 5, action: forward}
  - {ref: "§1.3 Fig. 6 (paper k=2, k1=4)", k: 2, k1: 6, action: right}
  - {ref: "§1.3 Fig. 7 (paper k=2, k1=5)", k: 2, k1: 9, action: forward}
  - {ref: "§1.3 Fig. 8 (paper k=2, k1=6)", k: 2, k1: 12, action: right}
  - {ref: "§1.3 Fig. 9 (paper k=2, k1=7)", k: 2, k1: 15, direction: cw, action: forward, contradicts: "wallspec tune changed this entry to left for a better lap rate; the tables are authoritative"}
  - {ref: "§1.3 Fig. 9 (paper k=2, k1=7)", k: 2, k1: 15, direction: ccw, action: right}
  - {ref: "§1.3 Fig. 10 (paper k=2, k1=8)", k: 2, k1: 24, direction: cw, action: forward}
  - {ref: "§1.3 Fig. 10 (paper k=2, k1=8)", k: 2, k1: 24, direction: ccw, action: right}
  - {ref: "§3 Fig. 21 (paper k=2, k1=2)", k: 2, k1: 2, direction: cw, action: forward, contradicts: "wallspec tune changed this entry to left for a better lap rate; the tables are authoritative"}
  - {ref: "§3 Fig. 21 (paper k=5, k1=2)", k: 9, k1: 2, direction: cw, action: right}
  - {ref: "§3 Fig. 21 (paper k=5, k1=5)", k: 9, k1: 9, direction: cw, action: right}
  - {ref: "§3 Fig. 21 (paper k=2, k1=5)", k: 2, k1: 9, direction: cw, action: forward}
  - {ref: "§3 Fig. 21 (paper k=7, k1=5)", k: 15, k1: 9, direction: cw, action: forward}
  - ref: "§3 Fig. 21 (paper k=5, k1=7)"
    k: 9
    k1: 15
    direction: cw
    action: forward
    contradicts: >-
      In the paper: The text reads the plotted value 0 (forward) for k = 5, k1 = 7, but Table 1 row 5 is "right" for every k1: with the left and front blocked the robot turns right.
  - {ref: "§3 Fig. 21 (paper k=8, k1=7)", k: 24, k1: 15, direction: cw, action: right}
  - {ref: "§3 Fig. 21 (paper k=7, k1=8)", k: 15, k1: 24, direction: cw, action: forward}
  - {ref: "§3 Fig. 22 (paper k=2, k1=2)", k: 2, k1: 2, direction: cw, action: forward, contradicts: "wallspec tune changed this entry to left for a better lap rate; the tables are authoritative"}
  - {ref: "§3 Fig. 22 (paper k=5, k1=2)", k: 9, k1: 2, direction: cw, action: right}
  - {ref: "§3 Fig. 22 (paper k=2, k1=5)", k: 2, k1: 9, direction: cw, action: forward}
  - {ref: "§3 Fig. 23 (paper k=6, k1=6)", k: 12, k1: 12, direction: ccw, action: left}
  - {ref: "§3 Fig. 23 (paper k=4, k1=6)", k: 6, k1: 12, direction: ccw, action: forward}
  - {ref: "§3 Fig. 23 (paper k=6, k1=4)", k: 12, k1: 6, direction: ccw, action: left}
  - {ref: "§3 Fig. 23 (paper k=8, k1=6)", k: 24, k1: 12, direction: ccw, action: left, contradicts: "wallspec tune changed this entry to right for a better lap rate; the tables are authoritative"}
  - {ref: "§3 Fig. 23 (paper k=7, k1=8)", k: 15, k1: 24, direction: ccw, action: forward}
  - {ref: "§3 Fig. 23 (paper k=7, k1=7)", k: 15, k1: 15, direction: ccw, action: forward}
  - {ref: "§3 Fig. 23 (paper k=8, k1=7)", k: 24, k1: 15, direction: ccw, action: left}
  - {ref: "§3 Fig. 23 (paper k=6, k1=7)", k: 12, k1: 15, direction: ccw, action: left}
  - {ref: "§3 Fig. 23 (paper k=7, k1=4)", k: 15, k1: 6, direction: ccw, action: forward, contradicts: "wallspec tune changed this entry to left for a better lap rate; the tables are authoritative"}
  - {ref: "§3 Fig. 23 (paper k=4, k1=7)", k: 6, k1: 15, direction: ccw, action: forward, contradicts: "wallspec tune changed this entry to right for a better lap rate; the tables are authoritative"}
  - {ref: "§3 Fig. 23 (paper k=4, k1=4)", k: 6, k1: 6, direction: ccw, action: forward, contradicts: "wallspec tune changed this entry to right for a better lap rate; the tables are authoritative"}
  - {ref: "§4 Fig. 29 (a)-(c), point A (paper k=5, k1=2)", k: 9, k1: 2, action: right}
  - {ref: "§4 Fig. 29 (d)-(f), point C (paper k=1, k1=2)", k: 1, k1: 2, action: left}
  - {ref: "§4 Fig. 29 (g)-(j), point B (paper k=1, k1=2)", k: 1, k1: 2, action: left}
