# expect-key: control.model.units[0]..mass
# why: a KEY_PATH is keys and [indices] joined by dots.
environment: {type: ground}
units:
  - slewing: {mass: 20, length: 2, EI: 1e4}
    alpha: {initial_deg: 10, mode: actuated}
control:
  settling_time: 2
  model:
    units[0]..mass: 30
  coordinates:
    alpha_1: {desired_deg: 0}
