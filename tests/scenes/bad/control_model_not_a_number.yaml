# expect-key: control.model.units[0].slewing.mass
# why: control.model changes numbers: a word is not one.
environment: {type: ground}
units:
  - slewing: {mass: 20, length: 2, EI: 1e4}
    alpha: {initial_deg: 10, mode: actuated}
control:
  settling_time: 2
  model:
    units[0].slewing.mass: heavy
  coordinates:
    alpha_1: {desired_deg: 0}
