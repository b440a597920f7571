# expect-key: control.shaping.mode
# why: a shaper's frequency (Hz) is > 0.
environment: {type: ground, gravity: none}
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    modes: 1
    alpha: {initial_deg: 0, mode: actuated}
control:
  settling_time: 0.1
  shaping: {type: zv, mode: 0}
  coordinates:
    alpha_1: {desired_deg: 0, ramps: [[0, 1.0, 5]]}
