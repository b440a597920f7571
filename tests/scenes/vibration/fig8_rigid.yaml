# Fig. 8's maneuver (scenes/fig8.yaml) on its rigid model: no modes, a rigid joint.  The
# feedback linearization is exact here, so the closed loop's linear model has the critically
# damped gains' double root -omega for each controlled coordinate (tests/vibration_test.cpp).
name: fig8_rigid
environment: {type: orbit, altitude: 400e3, gravity: gradient}
platform:
  mass: 120000
  length: 120
  EI: 5.5e8
  modes: 0
  pitch: {initial_deg: -89, mode: actuated}
base: {s: {initial: 0, mode: locked}}
units:
  - joint: {mass: 20, rotor_inertia: 10}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    deployable: {mass: 200, length: 7.5, EI: 5.5e5}
    modes: 0
    alpha: {initial_deg: 90, mode: actuated}
    length: {initial: 10, mode: actuated}
control:
  settling_time: 22.22
  coordinates:
    pitch: {desired_deg: -90}
    alpha_1: {desired_deg: 100}
    length_1: {desired: 12}
simulation: {t_end: 167, output_dt: 0.25, integrator: bdf, rtol: 1e-10}
