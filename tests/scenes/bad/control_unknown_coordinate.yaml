# expect-key: control.coordinates.alpha_2
# why: the scene has one unit, so alpha_2 is not one of its coordinates (alpha_1 is suggested).
platform:
  mass: 120000
  length: 120
  EI: 5.5e8
  modes: 1
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    alpha: {mode: actuated}
control:
  settling_time: 20
  coordinates:
    alpha_2: {desired_deg: 10}
