# bad spec: v_mps = 200, past the int16 mm/s of the generated motion table
meta:
  name: wallfollow
  c_prefix: wf
  title: Wall following combined with the historical motion state
  source: >-
    Jiang L., Zhang Y.-F., Zhu J.-Y., Lei B., Wang H., Gao X.-M. Research on efficient
    algorithm of robot along the wall combined with historical motion state.
    Acta Automatica Sinica, 2020, 46(6): 1166-1177. DOI 10.16383/j.aas.c190365
sensing:
  threshold_m: 0.7
  sensors:
    - {name: front, from_deg: -30, to_deg: 30}
    - {name: left, from_deg: 30, to_deg: 120}
    - {name: right, from_deg: -120, to_deg: -30}
states:
  1: {name: clear, when: {front: false, left: false, right: false}}
  2: {name: left_wall, when: {front: false, left: true, right: false}}
  3: {name: front_wall, when: {front: true, left: false, right: false}}
  4: {name: right_wall, when: {front: false, left: false, right: true}}
  5: {name: left_front, when: {front: true, left: true, right: false}}
  6: {name: right_front, when: {front: true, left: false, right: true}}
  7: {name: corridor, when: {front: false, left: true, right: true}}
  8: {name: dead_end, when: {front: true, left: true, right: true}}
actions:
  forward: {code: 0, v_mps: 200, omega_radps: 0.0}
  right: {code: -1, v_mps: 0.0, omega_radps: -0.3}
  left: {code: -2, v_mps: 0.0, omega_radps: 0.3}
  stop: {code: 1, v_mps: 0.0, omega_radps: 0.0}
table:
  columns: [1, 2, 3, 4, 5, 6, 7, 8]
  rows:
    1: [forward, left, fx, right, left, right, fx, fx]
    2: [forward, forward, forward, right, forward, right, fx, fx]
    3: [fx, left, fx, right, left, right, fx, fx]
    4: [forward, left, forward, forward, left, forward, fx, fx]
    5: [right, right, right, right, right, right, right, right]
    6: [left, left, left, left, left, left, left, left]
    7: [forward, forward, forward, forward, forward, forward, forward, forward]
    8: [fx, right, fx, left, right, left, fx, fx]
tiebreak:
  cw:
    columns: [1, 3, 7, 8]
    rows:
      1: [~, left, left, left]
      2: [~, ~, forward, forward]
      3: [right, right, left, left]
      4: [~, ~, left, left]
      8: [right, right, right, right]
  ccw:
    columns: [1, 3, 7, 8]
    rows:
      1: [~, right, right, right]
      2: [~, ~, right, right]
      3: [left, left, right, right]
      4: [~, ~, forward, forward]
      8: [left, left, left, left]
counter:
  width_bits: 8
  saturate: true
  increment_when_k1: [2]
  decrement_when_k1: [4]
  clockwise_when_at_least: 0
initial:
  k1: 1
  fx: 0
invalid_input:
  action: stop
  history: keep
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
examples:
  - {ref: "§1.3 Fig. 3", k: 2, k1: 1, action: forward}
  - {ref: "§1.3 Fig. 4", k: 2, k1: 2, action: forward}
  - {ref: "§1.3 Fig. 5", k: 2, k1: 3, action: forward}
  - ref: "§3 Fig. 21"
    k: 5
    k1: 7
    direction: cw
    action: forward
    contradicts: >-
      The text reads the plotted value 0 (forward) for k = 5, k1 = 7, but Table 1 row 5
      is "right" for every k1: with the left and front blocked the robot turns right.
