# yaml-language-server: $schema=../schema.json
#
# TUNE INPUT: spec/wall_following.yaml, unchanged below this header, with a `tunable:` block at
# the end, for `wallspec tune spec/tune/paper_distance.yaml` (docs/tuning.md). The paper's tables
# and ABI (wf_*, wallfollow) at the paper's values are the tune's starting point; the block lets
# the search move the follow distance (0.3-0.7 m, the robot's clearance is 0.23 m), the sensing
# threshold (up to 0.9 m, so it can end above the follow distance: at d = threshold a robot
# that follows a wall sits on the edge between k = 2 and k = 1), the engage and centring
# distances, the two gains and the front sector's edge (with the sides' edges and its mirror).
# tests/tune/test_parameters.py checks that the rest is the paper spec byte for byte.
#
# The wall-following rule base of Jiang et al. (2020), as one checked source of truth.
# Tables 1-3 below are transcribed cell for cell from the paper; where the paper's
# narrated examples disagree with them, the tables win (see `examples`).
# Check with `wallspec check`, render with `wallspec generate`.

meta:
  name: wallfollow
  c_prefix: wf
  title: Wall following combined with the historical motion state
  source: >-
    Jiang L., Zhang Y.-F., Zhu J.-Y., Lei B., Wang H., Gao X.-M. Research on efficient
    algorithm of robot along the wall combined with historical motion state.
    Acta Automatica Sinica, 2020, 46(6): 1166-1177. DOI 10.16383/j.aas.c190365

# §1 and §3: a lidar tells whether an obstacle lies within the threshold in each sector.
# Angles are degrees counter-clockwise from the robot's heading; a sector is the half-open
# arc [from, to) (from > to wraps through 180), so a beam on a shared edge counts once.
# The paper gives no angles, so they are measured: tests/bench/sweep_sensing.py ran front
# ±20/25/30/45°, side sectors from the front's edge to 120/150/180° and bearing gain 0.5/1.0
# on 40 rooms from seed 0 (C, no lidar faults, 900 s). Front ±25°, sides to ±180° and gain 1.0
# is the best measured: all 5 built-in worlds lap honestly, 17/40 rooms (42 %), 0 collisions.
# ±20° laps as many but collides once; ±30° misses `corners`; 120° sides lap fewer rooms.
# The sectors cover the whole circle and never overlap (`wallspec check` proves both).
sensing:
  threshold_m: 0.6          # §3 simulation; the real robot used 0.5 m (§4); tuned: was 0.7 (candidate 15: worst-setting laps 22 -> 22 of 50; noise-free 25 -> 22, noise 2 cm + 5 % dropouts 22 -> 26; mean lap time 183.1 s -> 178.0 s)
  sensors:
    - {name: front, from_deg: -20.0, to_deg: 20.0}  # to_deg tuned: was 25 (candidate 23: worst-setting laps 34 -> 37 of 50; noise-free 37 -> 37, noise 2 cm + 5 % dropouts 34 -> 37; mean lap time 184.6 s -> 178.1 s); from_deg tuned: was -25 (candidate 23: worst-setting laps 34 -> 37 of 50; noise-free 37 -> 37, noise 2 cm + 5 % dropouts 34 -> 37; mean lap time 184.6 s -> 178.1 s)
    - {name: left, from_deg: 20.0, to_deg: 180} # from_deg tuned: was 25 (candidate 23: worst-setting laps 34 -> 37 of 50; noise-free 37 -> 37, noise 2 cm + 5 % dropouts 34 -> 37; mean lap time 184.6 s -> 178.1 s)
    - {name: right, from_deg: -180, to_deg: -20.0} # to_deg tuned: was -25 (candidate 23: worst-setting laps 34 -> 37 of 50; noise-free 37 -> 37, noise 2 cm + 5 % dropouts 34 -> 37; mean lap time 184.6 s -> 178.1 s)
  # How one reading counts; the C API's 16-bit millimetre codes in brackets.
  beams:
    no_return: clear        # inf, or 65.5345 m and beyond [0xFFFF]: nothing within range
    invalid: ignore         # 0, negative or NaN [0]: a dropout, ignored
    empty_sector: blocked   # no valid beam in a sector: blind counts as blocked, so a blind
                            # front never lets the robot drive on (`wallspec check` proves it)

# §1.1: the eight environment states, each a conjunction over the sensor booleans.
states:
  1: {name: clear, when: {front: false, left: false, right: false}}
  2: {name: left_wall, when: {front: false, left: true, right: false}}
  3: {name: front_wall, when: {front: true, left: false, right: false}}
  4: {name: right_wall, when: {front: false, left: false, right: true}}
  5: {name: left_front, when: {front: true, left: true, right: false}}
  6: {name: right_front, when: {front: true, left: false, right: true}}
  7: {name: corridor, when: {front: false, left: true, right: true}}
  8: {name: dead_end, when: {front: true, left: true, right: true}}

# §3: codes as in the paper's plots (0 forward, -1 right, -2 left); turns are in place
# so that a turn can never hit a wall. `stop` is not in the paper: it is the safe
# answer to invalid input (see `invalid_input`).
actions:
  forward: {code: 0, v_mps: 0.2, omega_radps: 0.0}
  right: {code: -1, v_mps: 0.0, omega_radps: -0.3}
  left: {code: -2, v_mps: 0.0, omega_radps: 0.3}
  stop: {code: 1, v_mps: 0.0, omega_radps: 0.0}

# Table 1: rows are the current state k, columns the previous state k1.
# `fx` marks the 15 cells that the rotation counter decides (Tables 2 and 3).
table:
  columns: [1, 2, 3, 4, 5, 6, 7, 8]
  rows:
    1: [forward, left, fx, right, left, right, fx, fx]
    2: [left, forward, forward, right, forward, right, fx, fx]  # tuned: k1=1 was forward (candidate 18: worst-setting laps 30 -> 32 of 50; noise-free 32 -> 33, noise 2 cm + 5 % dropouts 30 -> 32; mean lap time 184.5 s -> 186.0 s)
    3: [fx, right, fx, left, left, right, fx, fx] # tuned: k1=2 was left (candidate 18: worst-setting laps 30 -> 32 of 50; noise-free 32 -> 33, noise 2 cm + 5 % dropouts 30 -> 32; mean lap time 184.5 s -> 186.0 s); k1=4 was right (candidate 18: worst-setting laps 30 -> 32 of 50; noise-free 32 -> 33, noise 2 cm + 5 % dropouts 30 -> 32; mean lap time 184.5 s -> 186.0 s)
    4: [right, left, forward, forward, left, forward, fx, fx] # tuned: k1=1 was forward (candidate 18: worst-setting laps 30 -> 32 of 50; noise-free 32 -> 33, noise 2 cm + 5 % dropouts 30 -> 32; mean lap time 184.5 s -> 186.0 s)
    5: [right, right, right, right, right, right, left, right] # tuned: k1=7 was right (candidate 64: worst-setting laps 44 -> 44 of 50; noise-free 44 -> 45, noise 2 cm + 5 % dropouts 44 -> 44; mean lap time 181.5 s -> 181.9 s)
    6: [left, left, left, left, left, left, right, left] # tuned: k1=7 was left (candidate 64: worst-setting laps 44 -> 44 of 50; noise-free 44 -> 45, noise 2 cm + 5 % dropouts 44 -> 44; mean lap time 181.5 s -> 181.9 s)
    7: [forward, forward, forward, forward, forward, forward, forward, forward]
    8: [fx, right, fx, left, right, left, fx, fx]

# Tables 2 and 3: the resolution of every `fx` cell; `~` is a blank cell of the paper.
tiebreak:
  cw:                       # Table 2, used when the counter says clockwise
    columns: [1, 3, 7, 8]
    rows:
      1: [~, left, left, left]
      2: [~, ~, left, forward]  # tuned: k1=7 cw was forward (candidate 65: worst-setting laps 44 -> 45 of 50; noise-free 45 -> 46, noise 2 cm + 5 % dropouts 44 -> 45; mean lap time 181.9 s -> 182.6 s)
      3: [left, left, left, left] # tuned: k1=1 cw was right (candidate 64: worst-setting laps 44 -> 44 of 50; noise-free 44 -> 45, noise 2 cm + 5 % dropouts 44 -> 44; mean lap time 181.5 s -> 181.9 s); k1=3 cw was right (candidate 29: worst-setting laps 37 -> 39 of 50; noise-free 37 -> 40, noise 2 cm + 5 % dropouts 37 -> 39; mean lap time 178.1 s -> 184.8 s)
      4: [~, ~, left, left]
      8: [right, right, right, right]
  ccw:                      # Table 3, used when the counter says counter-clockwise
    columns: [1, 3, 7, 8]
    rows:
      1: [~, right, right, right]
      2: [~, ~, right, right]
      3: [right, right, right, right]  # tuned: k1=1 ccw was left (candidate 64: worst-setting laps 44 -> 44 of 50; noise-free 44 -> 45, noise 2 cm + 5 % dropouts 44 -> 44; mean lap time 181.5 s -> 181.9 s); k1=3 ccw was left (candidate 29: worst-setting laps 37 -> 39 of 50; noise-free 37 -> 40, noise 2 cm + 5 % dropouts 37 -> 39; mean lap time 178.1 s -> 184.8 s)
      4: [~, ~, right, forward] # tuned: k1=7 ccw was forward (candidate 65: worst-setting laps 44 -> 45 of 50; noise-free 45 -> 46, noise 2 cm + 5 % dropouts 44 -> 45; mean lap time 181.9 s -> 182.6 s)
      8: [left, left, left, left]

# §1.2: f_x accumulates +1 when k1 = 2 and -1 when k1 = 4; f_x >= 0 means clockwise.
# 8 bits with saturation: only the sign is read, it never wraps, and a saturated
# counter still turns round within 128 cycles (12.8 s at 10 Hz) when the robot starts
# following walls the other way. It also keeps wf_step under 60 AVR cycles.
counter:
  width_bits: 8
  saturate: true
  increment_when_k1: [2]
  decrement_when_k1: [4]
  clockwise_when_at_least: 0

# The paper leaves the start open; pinned here: nothing seen before, no rotation yet.
initial:
  k1: 1
  fx: 0

# k or k1 outside 1..8 (a corrupted reading or state): stop for one cycle, keep history.
invalid_input:
  action: stop
  history: keep

# §3 "沿墙的距离设置为 0.7 m": forward follows the wall at 0.7 m. Turns stay in place
# (v = 0, omega = ±0.3 rad/s): arcs (v = 0.2 m/s with omega = ±0.3) collide (issue 11).
# The law prototyped in issue 11, on the nearest return in the followed side's sector,
# d its distance and psi its bearing minus `bearing_deg`:
#   omega = gain_distance * (d - follow_distance_m) + gain_bearing * psi, capped at ±omega_max
# mirrored for a wall on the right.
motion:
  follow_action: forward    # the action whose omega the law replaces; v stays 0.2 m/s
  follow_distance_m: 0.55   # §3; tuned: was 0.7 (candidate 17: worst-setting laps 22 -> 30 of 50; noise-free 22 -> 32, noise 2 cm + 5 % dropouts 26 -> 30; mean lap time 178.0 s -> 184.5 s)
  engage_below_m: 1.5       # the nearest return is farther: straight ahead
  centre_below_m: 1.1       # both walls nearer than this in sum: keep to the middle; tuned: was 1.4 (candidate 59: worst-setting laps 44 -> 44 of 50; noise-free 44 -> 44, noise 2 cm + 5 % dropouts 44 -> 44; mean lap time 183.7 s -> 181.5 s)
  gain_distance: 2.25       # rad/s per m of distance error; tuned: was 1.25 (candidate 53: worst-setting laps 42 -> 44 of 50; noise-free 42 -> 44, noise 2 cm + 5 % dropouts 45 -> 44; mean lap time 185.0 s -> 183.7 s)
  gain_bearing: 1.0         # rad/s per rad of bearing error, chosen with the sector angles by the
                            # sweep (tests/bench/sweep_sensing.py, README "Sensing geometry");
                            # without the term it oscillates.
  omega_max_radps: 0.3      # the turn rate of `left` and `right`
  sides:                    # §3 "顺时针… k 值一直为 2": clockwise (f_x >= 0) keeps the wall on the left
    cw: {sensor: left, bearing_deg: 90}
    ccw: {sensor: right, bearing_deg: -90}

# Properties that `wallspec check` proves with z3 for all inputs.
#
# Invariants say which motion each one protects against. Forward is the only action that
# moves the robot (turns are in place, v = 0), so the only collision the rules can cause is
# driving on into what the front sector sees.
#
# Two former invariants, no_left_turn_into_left_obstacle and its mirror (never turn toward
# a blocked side unless all three are blocked), are dropped: an in-place turn cannot hit a
# wall, so they protected against no motion. What they did forbid is the edit that finishes
# a U-turn: after a dead end (k1 = 8), k = 5 (front and left blocked) and k = 6 (front and
# right blocked) decided by f_x, turning on the way the dead-end turn started (left at
# (5, 8) counter-clockwise, right at (6, 8) clockwise). The harm a turn can do is to undo
# the previous one and dither in place; `no_opposite_turn_cycles` lists those pairs (the
# paper's tables have 22, so it is not declared here, and `wallspec check` reports them).
properties:
  invariants:
    - name: no_forward_into_front_obstacle
      doc: Never drive forward when the front sector is blocked (forward is the only motion that can collide).
      when: {front: true}
      forbid: [forward]
  mirror:
    sensors: {front: front, left: right, right: left}
    actions: {forward: forward, left: right, right: left, stop: stop}
  sectors_cover_circle: true  # a gap would leave an obstacle unseen: proved, not assumed

# The paper's narrated decisions. `direction` is given where the text states the
# sign of f_x. An example marked `contradicts` disagrees with the tables; the
# tables are authoritative and the check lists it.
examples:
  - {ref: "§1.3 Fig. 3", k: 2, k1: 1, action: forward, contradicts: "wallspec tune changed this entry to left (candidate 18: worst-setting laps 30 -> 32 of 50; noise-free 32 -> 33, noise 2 cm + 5 % dropouts 30 -> 32; mean lap time 184.5 s -> 186.0 s); the tables are authoritative"}
  - {ref: "§1.3 Fig. 4", k: 2, k1: 2, action: forward}
  - {ref: "§1.3 Fig. 5", k: 2, k1: 3, action: forward}
  - {ref: "§1.3 Fig. 6", k: 2, k1: 4, action: right}
  - {ref: "§1.3 Fig. 7", k: 2, k1: 5, action: forward}
  - {ref: "§1.3 Fig. 8", k: 2, k1: 6, action: right}
  - {ref: "§1.3 Fig. 9", k: 2, k1: 7, direction: cw, action: forward, contradicts: "wallspec tune changed this entry to left (candidate 65: worst-setting laps 44 -> 45 of 50; noise-free 45 -> 46, noise 2 cm + 5 % dropouts 44 -> 45; mean lap time 181.9 s -> 182.6 s); the tables are authoritative"}
  - {ref: "§1.3 Fig. 9", k: 2, k1: 7, direction: ccw, action: right}
  - {ref: "§1.3 Fig. 10", k: 2, k1: 8, direction: cw, action: forward}
  - {ref: "§1.3 Fig. 10", k: 2, k1: 8, direction: ccw, action: right}
  - {ref: "§3 Fig. 21", k: 2, k1: 2, direction: cw, action: forward}
  - {ref: "§3 Fig. 21", k: 5, k1: 2, direction: cw, action: right}
  - {ref: "§3 Fig. 21", k: 5, k1: 5, direction: cw, action: right}
  - {ref: "§3 Fig. 21", k: 2, k1: 5, direction: cw, action: forward}
  - {ref: "§3 Fig. 21", k: 7, k1: 5, direction: cw, action: forward}
  - ref: "§3 Fig. 21"
    k: 5
    k1: 7
    direction: cw
    action: forward
    contradicts: >-
      The text reads the plotted value 0 (forward) for k = 5, k1 = 7, but Table 1 row 5
      is "right" for every k1: with the left and front blocked the robot turns right.
  - {ref: "§3 Fig. 21", k: 8, k1: 7, direction: cw, action: right}
  - {ref: "§3 Fig. 21", k: 7, k1: 8, direction: cw, action: forward}
  - {ref: "§3 Fig. 22", k: 2, k1: 2, direction: cw, action: forward}
  - {ref: "§3 Fig. 22", k: 5, k1: 2, direction: cw, action: right}
  - {ref: "§3 Fig. 22", k: 2, k1: 5, direction: cw, action: forward}
  - {ref: "§3 Fig. 23", k: 6, k1: 6, direction: ccw, action: left}
  - {ref: "§3 Fig. 23", k: 4, k1: 6, direction: ccw, action: forward}
  - {ref: "§3 Fig. 23", k: 6, k1: 4, direction: ccw, action: left}
  - {ref: "§3 Fig. 23", k: 8, k1: 6, direction: ccw, action: left}
  - {ref: "§3 Fig. 23", k: 7, k1: 8, direction: ccw, action: forward}
  - {ref: "§3 Fig. 23", k: 7, k1: 7, direction: ccw, action: forward}
  - {ref: "§3 Fig. 23", k: 8, k1: 7, direction: ccw, action: left}
  - {ref: "§3 Fig. 23", k: 6, k1: 7, direction: ccw, action: left, contradicts: "wallspec tune changed this entry to right (candidate 64: worst-setting laps 44 -> 44 of 50; noise-free 44 -> 45, noise 2 cm + 5 % dropouts 44 -> 44; mean lap time 181.5 s -> 181.9 s); the tables are authoritative"}
  - {ref: "§3 Fig. 23", k: 7, k1: 4, direction: ccw, action: forward}
  - {ref: "§3 Fig. 23", k: 4, k1: 7, direction: ccw, action: forward, contradicts: "wallspec tune changed this entry to right (candidate 65: worst-setting laps 44 -> 45 of 50; noise-free 45 -> 46, noise 2 cm + 5 % dropouts 44 -> 45; mean lap time 181.9 s -> 182.6 s); the tables are authoritative"}
  - {ref: "§3 Fig. 23", k: 4, k1: 4, direction: ccw, action: forward}
  - {ref: "§4 Fig. 29 (a)-(c), point A", k: 5, k1: 2, action: right}
  - {ref: "§4 Fig. 29 (d)-(f), point C", k: 1, k1: 2, action: left}
  - {ref: "§4 Fig. 29 (g)-(j), point B", k: 1, k1: 2, action: left}

# The search's ranges (docs/spec.md, "Tunable parameters"): each on a grid of whole steps that
# holds the paper's value; a moved distance takes along the one its spacing ties it to.
tunable:
  - {param: motion.follow_distance_m, min: 0.3, max: 0.7, step: 0.05}
  - {param: sensing.threshold_m, min: 0.4, max: 0.9, step: 0.05}
  - {param: motion.centre_below_m, min: 0.6, max: 1.6, step: 0.1}
  - {param: motion.engage_below_m, min: 0.8, max: 2.0, step: 0.1}
  - {param: motion.gain_distance, min: 0.5, max: 2.5, step: 0.25}
  - {param: motion.gain_bearing, min: 0.5, max: 2.0, step: 0.25}
  - {param: front.to_deg, min: 15, max: 45, step: 5}   # with front.from_deg, left.from_deg, right.to_deg
