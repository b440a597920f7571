# A controller that can act at t = 0 and not later: a rigid platform of negligible inertia
# (0.3 kg, 1 cm) under a rigid arm that deploys from 7.6 to 14.9 m.  The eigenvalue ratio of the
# rigid model's Q'_dr,c is about J_platform / J_arm; the deployment raises J_arm until the ratio
# falls through the controller's limit of 1e-10 (9.8e-11 at t = 13.4 s), and the run ends there
# with status refused (tests/lifecycle_test.cpp).
name: refused_mid_run
environment: {type: orbit, altitude: 400e3, gravity: gradient}
platform:
  mass: 0.3
  length: 0.01
  EI: 5.5e8
  modes: 0
  pitch: {initial_deg: -89, mode: actuated}
base: {s: {initial: 0, mode: locked}}
units:
  - joint: {mass: 20, rotor_inertia: 0, stiffness: rigid}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    deployable: {mass: 200, length: 7.5, EI: 5.5e5}
    modes: 0
    alpha: {initial_deg: 90, mode: actuated}
    length: {initial: 7.6, mode: ramps, ramps: [[0, 20, 7.3]]}
control:
  settling_time: 22.22
  coordinates:
    pitch: {desired_deg: -90}
    alpha_1: {desired_deg: 100}
simulation: {t_end: 25, output_dt: 0.5, integrator: bdf, rtol: 1e-8}
