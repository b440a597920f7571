# expect-key: control.model
# why: the controller model may change numbers, not the coordinates (a flexible link adds one).
environment: {type: ground}
units:
  - slewing: {mass: 20, length: 2, EI: 1e4}
    alpha: {initial_deg: 10, mode: actuated}
control:
  settling_time: 2
  model:
    units[0].modes: 1
  coordinates:
    alpha_1: {desired_deg: 0}
