# expect-key: control.model.units[0].slewing.masss
# why: a KEY_PATH of control.model must name a key the scene takes (here a misspelt mass).
environment: {type: ground}
units:
  - slewing: {mass: 20, length: 2, EI: 1e4}
    alpha: {initial_deg: 10, mode: actuated}
control:
  settling_time: 2
  model:
    units[0].slewing.masss: 30
  coordinates:
    alpha_1: {desired_deg: 0}
