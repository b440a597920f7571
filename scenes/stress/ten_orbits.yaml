# Stress: case 1 for ten orbits (15.4 h).  Expected: completes; the energy variation stays of
# the order of the paper's 1e-12 % times the number of orbits (integration error accumulates).
# expect: completed
name: ten_orbits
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
    length: {initial: 10, mode: locked}
simulation: {t_end: 55540, output_dt: 10, integrator: bdf, rtol: 1e-10}
