# expect-key: control.shaping.mode
# why: auto needs a flexible mode, and a rigid arm has none.
environment: {type: ground, gravity: none}
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    modes: 0
    alpha: {initial_deg: 0, mode: actuated}
control:
  settling_time: 0.1
  shaping: {type: zv, mode: auto}
  coordinates:
    alpha_1: {desired_deg: 0, ramps: [[0, 1.0, 5]]}
