# yaml-language-server: $schema=schema.json
#
# What `wallspec tune` found from spec/tune/five_sector_distance.yaml (five sectors (wf5_*)), under the robust score: every
# candidate scored noise-free and with sigma 2 cm + 5 % dropouts, by its worst setting. The rows and
# parameters marked `# tuned:` differ from the paper's, each with its old value and the step
# that changed it. Found by
#   wallspec tune spec/tune/five_sector_distance.yaml --rooms 50 --seed 6000000 --holdout-rooms 200 --holdout-seed 1000000 --time 900
# (training rooms 6000000-6000049, 600 s a room); 79 candidates, 0 rejected by a proof.
# Training rooms, worst setting: 47/50 against the paper's 22/50.
# 200 held-out rooms (seeds 1000000-1000199): noise-free 176, noise 2 cm + 5 % dropouts 172 against the paper's noise-free 100, noise 2 cm + 5 % dropouts 98.
# See docs/tuning.md and docs/tune/. Check with `wallspec check spec/tuned_five_sector.yaml`, render with
# `wallspec generate spec/tuned_five_sector.yaml --out DIR`.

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
  threshold_m: 0.65  # tuned: was 0.7 (candidate 47: worst-setting laps 44 -> 47 of 50; noise-free 45 -> 48, noise 2 cm + 5 % dropouts 44 -> 47; mean lap time 209.9 s -> 214.0 s)
  sensors:
    - {name: front, from_deg: -20.0, to_deg: 20.0}  # to_deg tuned: was 25 (candidate 38: worst-setting laps 44 -> 44 of 50; noise-free 44 -> 45, noise 2 cm + 5 % dropouts 44 -> 44; mean lap time 231.7 s -> 240.7 s); from_deg tuned: was -25 (candidate 38: worst-setting laps 44 -> 44 of 50; noise-free 44 -> 45, noise 2 cm + 5 % dropouts 44 -> 44; mean lap time 231.7 s -> 240.7 s)
    - {name: front_left, from_deg: 20.0, to_deg: 60.0} # from_deg tuned: was 25 (candidate 38: worst-setting laps 44 -> 44 of 50; noise-free 44 -> 45, noise 2 cm + 5 % dropouts 44 -> 44; mean lap time 231.7 s -> 240.7 s); to_deg tuned: was 70 (candidate 12: worst-setting laps 38 -> 43 of 50; noise-free 39 -> 43, noise 2 cm + 5 % dropouts 38 -> 43; mean lap time 209.4 s -> 233.7 s)
    - {name: left, from_deg: 60.0, to_deg: 180} # from_deg tuned: was 70 (candidate 12: worst-setting laps 38 -> 43 of 50; noise-free 39 -> 43, noise 2 cm + 5 % dropouts 38 -> 43; mean lap time 209.4 s -> 233.7 s)
    - {name: right, from_deg: -180, to_deg: -60.0} # to_deg tuned: was -70 (candidate 12: worst-setting laps 38 -> 43 of 50; noise-free 39 -> 43, noise 2 cm + 5 % dropouts 38 -> 43; mean lap time 209.4 s -> 233.7 s)
    - {name: front_right, from_deg: -60.0, to_deg: -20.0} # to_deg tuned: was -25 (candidate 38: worst-setting laps 44 -> 44 of 50; noise-free 44 -> 45, noise 2 cm + 5 % dropouts 44 -> 44; mean lap time 231.7 s -> 240.7 s); from_deg tuned: was -70 (candidate 12: worst-setting laps 38 -> 43 of 50; noise-free 39 -> 43, noise 2 cm + 5 % dropouts 38 -> 43; mean lap time 209.4 s -> 233.7 s)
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
    2: [forward, left, forward, forward, forward, right, right, right, forward, forward, forward, right, right, right, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx]                                                                                                                                     # P(k) = 2; tuned: k1=2 was forward (candidate 6: worst-setting laps 22 -> 36 of 50; noise-free 25 -> 36, noise 2 cm + 5 % dropouts 22 -> 36; mean lap time 184.2 s -> 220.9 s)
    3: [forward, forward, forward, forward, forward, right, right, right, forward, forward, forward, right, right, right, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx]                                                                                                                                  # P(k) = 2
    4: [left, forward, forward, forward, forward, right, right, right, forward, forward, forward, right, right, right, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx]                                                                                                                                     # P(k) = 2; tuned: k1=1 was forward (candidate 14: worst-setting laps 43 -> 43 of 50; noise-free 43 -> 43, noise 2 cm + 5 % dropouts 43 -> 43; mean lap time 233.7 s -> 232.2 s)
    5: [fx, left, left, left, fx, right, right, right, left, left, left, right, right, right, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx]                                                                                                                                                              # P(k) = 3
    6: [forward, left, left, left, forward, right, forward, forward, left, left, left, forward, forward, forward, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx]                                                                                                                                          # P(k) = 4; tuned: k1=6 was forward (candidate 6: worst-setting laps 22 -> 36 of 50; noise-free 25 -> 36, noise 2 cm + 5 % dropouts 22 -> 36; mean lap time 184.2 s -> 220.9 s)
    7: [forward, left, left, left, forward, forward, forward, forward, left, left, left, forward, forward, forward, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx]                                                                                                                                        # P(k) = 4
    8: [right, left, left, left, forward, forward, forward, forward, left, left, left, forward, forward, forward, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx]                                                                                                                                          # P(k) = 4; tuned: k1=1 was forward (candidate 14: worst-setting laps 43 -> 43 of 50; noise-free 43 -> 43, noise 2 cm + 5 % dropouts 43 -> 43; mean lap time 233.7 s -> 232.2 s)
    9: [right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right]                                                                                               # P(k) = 5
    10: [right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right]                                                                                               # P(k) = 5
    11: [right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right]                                                                                               # P(k) = 5
    12: [left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left]                                                                                                                              # P(k) = 6
    13: [left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left]                                                                                                                              # P(k) = 6
    14: [left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left]                                                                                                                              # P(k) = 6
    15: [forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward]                                 # P(k) = 7
    16: [forward, left, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward]                                    # P(k) = 7; tuned: k1=2 was forward (candidate 30: worst-setting laps 44 -> 44 of 50; noise-free 44 -> 44, noise 2 cm + 5 % dropouts 44 -> 44; mean lap time 233.6 s -> 231.7 s)
    17: [forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward]                                 # P(k) = 7
    18: [forward, forward, forward, forward, forward, right, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward]                                   # P(k) = 7; tuned: k1=6 was forward (candidate 30: worst-setting laps 44 -> 44 of 50; noise-free 44 -> 44, noise 2 cm + 5 % dropouts 44 -> 44; mean lap time 233.6 s -> 231.7 s)
    19: [forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward]                                 # P(k) = 7
    20: [forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward]                                 # P(k) = 7
    21: [forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward]                                 # P(k) = 7
    22: [forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward]                                 # P(k) = 7
    23: [forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward]                                 # P(k) = 7
    24: [fx, right, right, right, fx, left, left, left, right, right, right, left, left, left, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx]                                                                                                                                                              # P(k) = 8
    25: [fx, right, right, right, fx, left, left, left, right, right, right, left, left, left, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx]                                                                                                                                                              # P(k) = 8
    26: [fx, right, right, right, fx, left, left, left, right, right, right, left, left, left, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx]                                                                                                                                                              # P(k) = 8
    27: [fx, right, right, right, fx, left, left, left, right, right, right, left, left, left, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx]                                                                                                                                                              # P(k) = 8
    28: [fx, right, right, right, fx, left, left, left, right, right, right, left, left, left, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx]                                                                                                                                                              # P(k) = 8
    29: [fx, right, right, right, fx, left, left, left, right, right, right, left, left, left, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx]                                                                                                                                                              # P(k) = 8
    30: [fx, right, right, right, fx, left, left, left, right, right, right, left, left, left, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx]                                                                                                                                                              # P(k) = 8
    31: [fx, right, right, right, fx, left, left, left, right, right, right, left, left, left, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx]                                                                                                                                                              # P(k) = 8
    32: [fx, right, right, right, fx, left, left, left, right, right, right, left, left, left, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx, fx]                                                                                                                                                              # P(k) = 8

# Tables 2 and 3: cell (k, k1) is the paper's tie-break (P(k), P(k1)); `~` where Table 1 decides.
tiebreak:
  cw:
    # P(k1): 1, 3, 7, 7, 7, 7, 7, 7, 7, 7, 7, 8, 8, 8, 8, 8, 8, 8, 8, 8
    columns: [1, 5, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32]
    rows:
      1: [~, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left]                                                                                 # P(k) = 1
      2: [~, ~, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward]                                 # P(k) = 2
      3: [~, ~, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward]                                 # P(k) = 2
      4: [~, ~, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward]                                 # P(k) = 2
      5: [right, right, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left]                                                                            # P(k) = 3
      6: [~, ~, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left]                                                                                    # P(k) = 4
      7: [~, ~, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left]                                                                                    # P(k) = 4
      8: [~, ~, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left]                                                                                    # P(k) = 4
      24: [right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right]                                                           # P(k) = 8
      25: [right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right]                                                           # P(k) = 8
      26: [right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right]                                                           # P(k) = 8
      27: [right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right]                                                           # P(k) = 8
      28: [right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right]                                                           # P(k) = 8
      29: [right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right]                                                           # P(k) = 8
      30: [right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right]                                                           # P(k) = 8
      31: [right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right]                                                           # P(k) = 8
      32: [right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right]                                                           # P(k) = 8
  ccw:
    # P(k1): 1, 3, 7, 7, 7, 7, 7, 7, 7, 7, 7, 8, 8, 8, 8, 8, 8, 8, 8, 8
    columns: [1, 5, 15, 16, 17, 18, 19, 20, 21, 22, 23, 24, 25, 26, 27, 28, 29, 30, 31, 32]
    rows:
      1: [~, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right]                                                               # P(k) = 1
      2: [~, ~, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right]                                                                   # P(k) = 2
      3: [~, ~, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right]                                                                   # P(k) = 2
      4: [~, ~, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right]                                                                   # P(k) = 2
      5: [left, left, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right, right]                                                             # P(k) = 3
      6: [~, ~, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward]                                 # P(k) = 4
      7: [~, ~, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward]                                 # P(k) = 4
      8: [~, ~, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward, forward]                                 # P(k) = 4
      24: [left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left]                                                                              # P(k) = 8
      25: [left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left]                                                                              # P(k) = 8
      26: [left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left]                                                                              # P(k) = 8
      27: [left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left]                                                                              # P(k) = 8
      28: [left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left]                                                                              # P(k) = 8
      29: [left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left]                                                                              # P(k) = 8
      30: [left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left]                                                                              # P(k) = 8
      31: [left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left]                                                                              # P(k) = 8
      32: [left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left, left]                                                                              # P(k) = 8

# The paper counts +1 when k1 is in [2] and -1 when k1 is in [4];
# here for every state that maps to one of those.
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
  centre_below_m: 1.6  # tuned: was 1.4 (candidate 19: worst-setting laps 43 -> 44 of 50; noise-free 43 -> 44, noise 2 cm + 5 % dropouts 43 -> 44; mean lap time 232.2 s -> 233.6 s)
  gain_distance: 0.5 # tuned: was 1.25 (candidate 44: worst-setting laps 44 -> 44 of 50; noise-free 45 -> 45, noise 2 cm + 5 % dropouts 44 -> 44; mean lap time 240.7 s -> 209.9 s)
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
  - {ref: "§1.3 Fig. 4 (paper k=2, k1=2)", k: 2, k1: 2, action: forward, contradicts: "wallspec tune changed this entry to left (candidate 6: worst-setting laps 22 -> 36 of 50; noise-free 25 -> 36, noise 2 cm + 5 % dropouts 22 -> 36; mean lap time 184.2 s -> 220.9 s); the tables are authoritative"}
  - {ref: "§1.3 Fig. 5 (paper k=2, k1=3)", k: 2, k1: 5, action: forward}
  - {ref: "§1.3 Fig. 6 (paper k=2, k1=4)", k: 2, k1: 6, action: right}
  - {ref: "§1.3 Fig. 7 (paper k=2, k1=5)", k: 2, k1: 9, action: forward}
  - {ref: "§1.3 Fig. 8 (paper k=2, k1=6)", k: 2, k1: 12, action: right}
  - {ref: "§1.3 Fig. 9 (paper k=2, k1=7)", k: 2, k1: 15, direction: cw, action: forward}
  - {ref: "§1.3 Fig. 9 (paper k=2, k1=7)", k: 2, k1: 15, direction: ccw, action: right}
  - {ref: "§1.3 Fig. 10 (paper k=2, k1=8)", k: 2, k1: 24, direction: cw, action: forward}
  - {ref: "§1.3 Fig. 10 (paper k=2, k1=8)", k: 2, k1: 24, direction: ccw, action: right}
  - {ref: "§3 Fig. 21 (paper k=2, k1=2)", k: 2, k1: 2, direction: cw, action: forward, contradicts: "wallspec tune changed this entry to left (candidate 6: worst-setting laps 22 -> 36 of 50; noise-free 25 -> 36, noise 2 cm + 5 % dropouts 22 -> 36; mean lap time 184.2 s -> 220.9 s); the tables are authoritative"}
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
  - {ref: "§3 Fig. 22 (paper k=2, k1=2)", k: 2, k1: 2, direction: cw, action: forward, contradicts: "wallspec tune changed this entry to left (candidate 6: worst-setting laps 22 -> 36 of 50; noise-free 25 -> 36, noise 2 cm + 5 % dropouts 22 -> 36; mean lap time 184.2 s -> 220.9 s); the tables are authoritative"}
  - {ref: "§3 Fig. 22 (paper k=5, k1=2)", k: 9, k1: 2, direction: cw, action: right}
  - {ref: "§3 Fig. 22 (paper k=2, k1=5)", k: 2, k1: 9, direction: cw, action: forward}
  - {ref: "§3 Fig. 23 (paper k=6, k1=6)", k: 12, k1: 12, direction: ccw, action: left}
  - {ref: "§3 Fig. 23 (paper k=4, k1=6)", k: 6, k1: 12, direction: ccw, action: forward}
  - {ref: "§3 Fig. 23 (paper k=6, k1=4)", k: 12, k1: 6, direction: ccw, action: left}
  - {ref: "§3 Fig. 23 (paper k=8, k1=6)", k: 24, k1: 12, direction: ccw, action: left}
  - {ref: "§3 Fig. 23 (paper k=7, k1=8)", k: 15, k1: 24, direction: ccw, action: forward}
  - {ref: "§3 Fig. 23 (paper k=7, k1=7)", k: 15, k1: 15, direction: ccw, action: forward}
  - {ref: "§3 Fig. 23 (paper k=8, k1=7)", k: 24, k1: 15, direction: ccw, action: left}
  - {ref: "§3 Fig. 23 (paper k=6, k1=7)", k: 12, k1: 15, direction: ccw, action: left}
  - {ref: "§3 Fig. 23 (paper k=7, k1=4)", k: 15, k1: 6, direction: ccw, action: forward}
  - {ref: "§3 Fig. 23 (paper k=4, k1=7)", k: 6, k1: 15, direction: ccw, action: forward}
  - {ref: "§3 Fig. 23 (paper k=4, k1=4)", k: 6, k1: 6, direction: ccw, action: forward, contradicts: "wallspec tune changed this entry to right (candidate 6: worst-setting laps 22 -> 36 of 50; noise-free 25 -> 36, noise 2 cm + 5 % dropouts 22 -> 36; mean lap time 184.2 s -> 220.9 s); the tables are authoritative"}
  - {ref: "§4 Fig. 29 (a)-(c), point A (paper k=5, k1=2)", k: 9, k1: 2, action: right}
  - {ref: "§4 Fig. 29 (d)-(f), point C (paper k=1, k1=2)", k: 1, k1: 2, action: left}
  - {ref: "§4 Fig. 29 (g)-(j), point B (paper k=1, k1=2)", k: 1, k1: 2, action: left}

# The search's ranges (docs/spec.md, "Tunable parameters"); each sector edge moves with the
# neighbouring sector's edge and its mirror image.
tunable:
  - {param: motion.follow_distance_m, min: 0.3, max: 0.7, step: 0.05}
  - {param: sensing.threshold_m, min: 0.4, max: 0.9, step: 0.05}
  - {param: motion.centre_below_m, min: 0.6, max: 1.6, step: 0.1}
  - {param: motion.engage_below_m, min: 0.8, max: 2.0, step: 0.1}
  - {param: motion.gain_distance, min: 0.5, max: 2.5, step: 0.25}
  - {param: motion.gain_bearing, min: 0.5, max: 2.0, step: 0.25}
  - {param: front.to_deg, min: 15, max: 40, step: 5}         # with front_left.from_deg and the mirror edges
  - {param: front_left.to_deg, min: 50, max: 100, step: 10}  # with left.from_deg and the mirror edges
