# A rest-to-rest slew of a one-mode ground arm near its bending frequency (tests/shaping_test.cpp):
# the paper's 7.5 m, 200 kg, EI 5.5e5 link on a hub of rotor inertia 2e4 kg m^2, slewed 5 deg by a
# sine ramp of 1 s (1.4 periods of the held arm's 1.43 Hz: the unshaped slew leaves the arm
# ringing), tracked tightly (2 % settling in 0.1 s: omega_c = 58 rad/s, 6.5 times the mode).
# Undamped: the residual vibration keeps its amplitude after the maneuver.  `flexsim modes` (the
# open loop, alpha_1 free) gives 1.553 Hz; the closed loop rings near the held arm's 1.429 Hz.
name: slew_shaping
environment: {type: ground, gravity: none}
units:
  - joint: {rotor_inertia: 20000}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    modes: 1
    alpha: {initial_deg: 0, mode: actuated}
control:
  settling_time: 0.1
  coordinates:
    alpha_1: {desired_deg: 0, ramps: [[0, 1.0, 5]]}
simulation: {t_end: 8, output_dt: 0.01, integrator: bdf, rtol: 1e-10}
