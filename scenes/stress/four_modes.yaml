# Stress: case 1 with 4 transverse modes on the platform and on the unit (highest unit mode
# ~ 300 rad/s with the payload, platform 14.1 rad/s... up to ~25 rad/s).  Expected: completes with
# a bounded residual under every integrator.
# expect: completed
name: four_modes
environment: {type: orbit, altitude: 400e3, gravity: gradient}
platform:
  mass: 120000
  length: 120
  EI: 5.5e8
  modes: 4
  pitch: {initial_deg: 30, mode: free}
  deflection: {initial: [1.0, 0.1, 0.01, 0.001]}
base: {s: {initial: 60, mode: locked}}
units:
  - joint: {mass: 20, rotor_inertia: 10, stiffness: 1e4}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    deployable: {mass: 200, length: 7.5, EI: 5.5e5}
    modes: 4
    payload: {mass: 400}
    alpha: {initial_deg: 50, mode: locked}
    length: {initial: 10, mode: locked}
simulation: {t_end: 20, output_dt: 0.1, integrator: bdf, rtol: 1e-10}
