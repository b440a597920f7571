# expect-key: control.vibration.gain
# why: a rate feedback's gain G (s) is >= 0: a negative one feeds the root moment's rate back with the sign that undamps.
environment: {type: ground, gravity: none}
units:
  - joint: {rotor_inertia: 20000}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    modes: 1
    alpha: {initial_deg: 0, mode: actuated}
control:
  settling_time: 0.1
  vibration: {type: rate_feedback, gain: -1}
  coordinates:
    alpha_1: {desired_deg: 5}
