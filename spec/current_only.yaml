# yaml-language-server: $schema=schema.json
#
# The current-state-only baseline that the paper compares against in §4, Fig. 26:
# the action depends on the current state k alone, so every Table 1 row repeats one
# action, no cell is counter-decided and no tie-break tables exist. Same sensing,
# states and actions as spec/wall_following.yaml, so only the rule base differs.

meta:
  name: wallfollow_current
  c_prefix: wf
  title: Wall following from the current state only (the paper's Fig. 26 baseline)
  source: >-
    Baseline of Jiang L. et al., Acta Automatica Sinica, 2020, 46(6): 1166-1177, §4 and
    Fig. 26: the same eight states, with the direction judged from the current state only.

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
  forward: {code: 0, v_mps: 0.2, omega_radps: 0.0}
  right: {code: -1, v_mps: 0.0, omega_radps: -0.3}
  left: {code: -2, v_mps: 0.0, omega_radps: 0.3}
  stop: {code: 1, v_mps: 0.0, omega_radps: 0.0}

# One rule per current state; each row ignores k1.
table:
  columns: [1, 2, 3, 4, 5, 6, 7, 8]
  rows:
    # 1 clear: nothing within reach, nothing to react to: go on.
    1: [forward, forward, forward, forward, forward, forward, forward, forward]
    # 2 wall on the left only: follow it.
    2: [forward, forward, forward, forward, forward, forward, forward, forward]
    # 3 wall ahead only: turn right, the paper's choice at f_x = 0 (Table 2, k = 3);
    #   without history there is no direction to tell it otherwise.
    3: [right, right, right, right, right, right, right, right]
    # 4 wall on the right only: follow it.
    4: [forward, forward, forward, forward, forward, forward, forward, forward]
    # 5 left and front blocked (inner corner): turn right, the only open side.
    5: [right, right, right, right, right, right, right, right]
    # 6 right and front blocked (inner corner): turn left, the only open side.
    6: [left, left, left, left, left, left, left, left]
    # 7 left and right blocked (corridor): forward, the only open way.
    7: [forward, forward, forward, forward, forward, forward, forward, forward]
    # 8 all blocked (dead end): turn right to turn round, as for state 3.
    8: [right, right, right, right, right, right, right, right]

# Kept so the controller interface is the same; no rule reads it.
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

# The same safety invariants as the paper spec. No mirror property: the fixed right
# turn for states 3 and 8 is exactly the asymmetry that history removes.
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
