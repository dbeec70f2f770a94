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
    - {name: front, from_deg: -25, to_deg: 25}
    - {name: left, from_deg: 25, to_deg: 180}
    - {name: right, from_deg: -180, to_deg: -25}
  # How one reading counts; the C API's 16-bit millimetre codes in brackets.
  beams:
    no_return: clear        # inf, or 65.5345 m and beyond [0xFFFF]: nothing within range
    invalid: ignore         # 0, negative or NaN [0]: a dropout, ignored
    empty_sector: blocked   # no valid beam in a sector: blind counts as blocked, so a blind
                            # front never lets the robot drive on (`wallspec check` proves it)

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

# §3 "沿墙的距离设置为 0.7 m": forward follows the wall at 0.7 m. Turns stay in place
# (v = 0, omega = ±0.3 rad/s): arcs (v = 0.2 m/s with omega = ±0.3) collide (issue 11).
# The law prototyped in issue 11, on the nearest return in the followed side's sector,
# d its distance and psi its bearing minus `bearing_deg`:
#   omega = gain_distance * (d - follow_distance_m) + gain_bearing * psi, capped at ±omega_max
# mirrored for a wall on the right.
motion:
  follow_action: forward    # the action whose omega the law replaces; v stays 0.2 m/s
  follow_distance_m: 0.7    # §3
  engage_below_m: 1.5       # the nearest return is farther: straight ahead
  centre_below_m: 1.4       # both walls nearer than this in sum: keep to the middle
  gain_distance: 1.25       # rad/s per m of distance error
  gain_bearing: 1.0         # rad/s per rad of bearing error, chosen with the sector angles by the
                            # sweep (tests/bench/sweep_sensing.py, README "Sensing geometry");
                            # without the term it oscillates.
  omega_max_radps: 0.3      # the turn rate of `left` and `right`
  sides:                    # §3 "顺时针… k 值一直为 2": clockwise (f_x >= 0) keeps the wall on the left
    cw: {sensor: left, bearing_deg: 90}
    ccw: {sensor: right, bearing_deg: -90}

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
