# expect-key: control.vibration
# why: rate feedback acts through a controlled joint on its unit's root moment, and this arm's unit does not bend (only the platform does).
platform:
  mass: 120000
  length: 120
  EI: 5.5e8
  modes: 1
  pitch: {initial_deg: 0, mode: locked}
base:
  s: {initial: 60, mode: locked}
units:
  - joint: {mass: 20, rotor_inertia: 10}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    modes: 0
    alpha: {initial_deg: 0, mode: actuated}
control:
  settling_time: 10
  vibration: {type: rate_feedback, gain: 1}
  coordinates:
    alpha_1: {desired_deg: 5}
