# Stress: case 1 with a joint stiffness of 1e8 N m/rad (rotor mode at sqrt(K/J_R) = 3.2e3 rad/s).
# Expected: BDF completes with a bounded energy residual; explicit methods need ~1e4 steps per
# second of simulated time and either complete slowly or stop with "too much work".
# expect: completed
name: joint_1e8
environment: {type: orbit, altitude: 400e3, gravity: gradient}
platform:
  mass: 120000
  length: 120
  EI: 5.5e8
  modes: 1
  pitch: {initial_deg: 30, mode: free}
  deflection: {initial: [1.0]}
base: {s: {initial: 60, mode: locked}}
units:
  - joint: {mass: 20, rotor_inertia: 10, stiffness: 1e8}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    deployable: {mass: 200, length: 7.5, EI: 5.5e5}
    modes: 1
    payload: {mass: 400}
    alpha: {initial_deg: 50, mode: locked}
    length: {initial: 10, mode: locked}
simulation: {t_end: 20, output_dt: 0.1, integrator: bdf, rtol: 1e-10}
