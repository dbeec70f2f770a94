# yaml-language-server: $schema=schema.json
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
# Angles are degrees counter-clockwise from the robot's heading; a sector is [from, to].
# The paper gives no angles; these split the forward half-plane and a little behind it.
sensing:
  threshold_m: 0.7          # §3 simulation; the real robot used 0.5 m (§4)
  sensors:
    - {name: front, from_deg: -30, to_deg: 30}
    - {name: left, from_deg: 30, to_deg: 120}
    - {name: right, from_deg: -120, to_deg: -30}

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
    1: [forward, left, fx, right, forward, forward, fx, fx]
    2: [forward, forward, forward, right, forward, right, fx, fx]
    3: [fx, left, fx, right, left, right, fx, fx]
    4: [forward, left, forward, forward, left, forward, fx, fx]
    5: [right, right, right, right, right, right, right, right]
    6: [left, left, left, left, left, left, left, left]
    7: [forward, forward, forward, forward, forward, forward, forward, forward]
    8: [fx, right, fx, left, right, left, fx, fx]

# Tables 2 and 3: the resolution of every `fx` cell; `~` is a blank cell of the paper.
tiebreak:
  cw:                       # Table 2, used when the counter says clockwise
    columns: [1, 3, 7, 8]
    rows:
      1: [~, left, left, left]
      2: [~, ~, forward, forward]
      3: [right, right, left, left]
      4: [~, ~, left, left]
      8: [right, right, right, right]
  ccw:                      # Table 3, used when the counter says counter-clockwise
    columns: [1, 3, 7, 8]
    rows:
      1: [~, right, right, right]
      2: [~, ~, right, right]
      3: [left, left, right, right]
      4: [~, ~, forward, forward]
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

# Properties that `wallspec check` proves with z3 for all inputs.
properties:
  invariants:
    - name: no_forward_into_front_obstacle
      doc: Never drive forward when the front sector is blocked.
      when: {front: true}
      forbid: [forward]
    - name: no_left_turn_into_left_obstacle
      doc: Never turn toward a blocked left side unless all three sides are blocked.
      when: {left: true}
      unless: {front: true, left: true, right: true}
      forbid: [left]
    - name: no_right_turn_into_right_obstacle
      doc: Never turn toward a blocked right side unless all three sides are blocked.
      when: {right: true}
      unless: {front: true, left: true, right: true}
      forbid: [right]
  mirror:
    sensors: {front: front, left: right, right: left}
    actions: {forward: forward, left: right, right: left, stop: stop}

# The paper's narrated decisions. `direction` is given where the text states the
# sign of f_x. An example marked `contradicts` disagrees with the tables; the
# tables are authoritative and the check lists it.
examples:
  - {ref: "§1.3 Fig. 3", k: 2, k1: 1, action: forward}
  - {ref: "§1.3 Fig. 4", k: 2, k1: 2, action: forward}
  - {ref: "§1.3 Fig. 5", k: 2, k1: 3, action: forward}
  - {ref: "§1.3 Fig. 6", k: 2, k1: 4, action: right}
  - {ref: "§1.3 Fig. 7", k: 2, k1: 5, action: forward}
  - {ref: "§1.3 Fig. 8", k: 2, k1: 6, action: right}
  - {ref: "§1.3 Fig. 9", k: 2, k1: 7, direction: cw, action: forward}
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
  - {ref: "§3 Fig. 23", k: 6, k1: 7, direction: ccw, action: left}
  - {ref: "§3 Fig. 23", k: 7, k1: 4, direction: ccw, action: forward}
  - {ref: "§3 Fig. 23", k: 4, k1: 7, direction: ccw, action: forward}
  - {ref: "§3 Fig. 23", k: 4, k1: 4, direction: ccw, action: forward}
  - {ref: "§4 Fig. 29 (a)-(c), point A", k: 5, k1: 2, action: right}
  - {ref: "§4 Fig. 29 (d)-(f), point C", k: 1, k1: 2, action: left}
  - {ref: "§4 Fig. 29 (g)-(j), point B", k: 1, k1: 2, action: left}
