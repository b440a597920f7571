# Stress: a telescopic unit held at the max end of its range, l = 15 m (fully deployed: the segments only touch at x = 7.5 m).
# Expected: completes with a bounded residual (the shape integrals are continuous at both ends).
# expect: completed
name: length_max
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
  - joint: {mass: 20, rotor_inertia: 10, stiffness: 1e4}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    deployable: {mass: 200, length: 7.5, EI: 5.5e5}
    modes: 1
    payload: {mass: 400}
    alpha: {initial_deg: 50, mode: locked}
    length: {initial: 15, mode: locked}
simulation: {t_end: 100, output_dt: 0.1, integrator: bdf, rtol: 1e-10}
