# expect-key: control.coordinates.alpha_1
# why: only an actuated coordinate can be controlled (alpha is locked by default).
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}
control:
  settling_time: 20
  coordinates:
    alpha_1: {desired_deg: 10}
