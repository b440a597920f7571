# expect-key: control.coordinates.alpha_1.ramps[0]
# why: the desired slew takes alpha from 0 to 120 deg, beyond its limits_deg [-45, 90].
environment: {type: ground, gravity: none}
units:
  - slewing: {mass: 20, length: 2, EI: 1e4}
    alpha: {mode: actuated, limits_deg: [-45, 90]}
control:
  settling_time: 5
  coordinates:
    alpha_1: {desired_deg: 0, ramps: [[0, 10, 120]]}
