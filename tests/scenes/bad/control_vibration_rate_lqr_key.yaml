# expect-key: control.vibration.q
# why: q, q_rate and r are the LQR's weights; a rate feedback takes its gain only.
environment: {type: ground, gravity: none}
units:
  - joint: {rotor_inertia: 20000}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    modes: 1
    alpha: {initial_deg: 0, mode: actuated}
control:
  settling_time: 0.1
  vibration: {type: rate_feedback, gain: 1, q: 10}
  coordinates:
    alpha_1: {desired_deg: 5}
