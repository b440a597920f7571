# Feedback-linearization control (MODEL.md section 5) of pitch, slew and deployment: the pitch
# held at the local horizontal, a ramped slew with explicit gains, a limited deployment force.
environment: {type: orbit}
platform:
  mass: 120000
  length: 120
  EI: 5.5e8
  modes: 1
  pitch: {initial_deg: -89, mode: actuated}
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    deployable: {mass: 200, length: 7.5, EI: 5.5e5}
    alpha: {initial_deg: 90, mode: actuated}
    length: {initial: 10, mode: actuated}
control:
  settling_time: 22.22
  coordinates:
    pitch: {desired_deg: -90}
    alpha_1: {desired_deg: 90, ramps: [[0, 20, 10]], kp: 0.5, kv: 1.4}
    length_1: {desired: 12, settling_time: 30, u_max: 500}
simulation: {t_end: 60}
