# Fig. 8's manipulator (scenes/fig8.yaml) at the end of its maneuver (pitch -90 deg, alpha 100 deg,
# l = 12 m, at rest) with its link deflected by 1 mm: the free decay of the vibration under the
# feedback linearization and the LQR of control.vibration (its default weights), whose envelope
# vibration_test fits against the design's root (tests/vibration_test.cpp).
name: fig8_after
environment: {type: orbit, altitude: 400e3, gravity: gradient}
platform:
  mass: 120000
  length: 120
  EI: 5.5e8
  modes: 1
  pitch: {initial_deg: -90, mode: actuated}
base: {s: {initial: 0, mode: locked}}
units:
  - joint: {mass: 20, rotor_inertia: 10, stiffness: 1e4}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    deployable: {mass: 200, length: 7.5, EI: 5.5e5}
    modes: 1
    deflection: {initial: [1e-3]}
    alpha: {initial_deg: 100, mode: actuated}
    length: {initial: 12, mode: actuated}
control:
  settling_time: 22.22
  vibration: {type: lqr}
  coordinates:
    pitch: {desired_deg: -90}
    alpha_1: {desired_deg: 100}
    length_1: {desired: 12}
simulation: {t_end: 8, output_dt: 0.01, integrator: bdf, rtol: 1e-10}
