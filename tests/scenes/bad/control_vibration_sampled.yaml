# expect-key: control.vibration
# why: the sampled loop holds the controller's inputs alone, so control.vibration beside sample_period or delay would not act (it ran without it, silently, before it was refused).
environment: {type: ground, gravity: none}
units:
  - joint: {rotor_inertia: 20000}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    modes: 1
    alpha: {initial_deg: 0, mode: actuated}
control:
  settling_time: 0.1
  sample_period: 0.001
  vibration: {type: rate_feedback, gain: 4}
  coordinates:
    alpha_1: {desired_deg: 5}
