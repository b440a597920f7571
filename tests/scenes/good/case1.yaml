# The paper's case 1 (MODEL.md section 7): one telescopic unit at the platform's end,
# joint and length locked, 30 degrees of pitch and 1 m of platform deflection at t = 0.
name: case1
environment: {type: orbit, altitude: 400e3, gravity: gradient}
platform:
  mass: 120000
  length: 120
  EI: 5.5e8
  modes: 1
  pitch: {initial_deg: 30}
  deflection: {initial: [1.0], rate: [0.0]}
base:
  s: {initial: 60, mode: locked}
units:
  - joint: {mass: 20, rotor_inertia: 10, stiffness: 1e4, damping: 0}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    deployable: {mass: 200, length: 7.5, EI: 5.5e5}
    modes: 1
    payload: {mass: 400}
    alpha: {initial_deg: 50, mode: locked}
    length: {initial: 10, mode: locked}
    deflection: {initial: [0.0]}
simulation: {t_end: 600, output_dt: 0.5, integrator: bdf, rtol: 1e-10}
