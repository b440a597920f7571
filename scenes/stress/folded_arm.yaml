# Stress: a two-unit arm folded back on itself (alpha_2 = 179 deg: the second unit lies along
# the first, its tip back near the base), free joints, a platform deflection of 1 m.
# Expected: completes with a bounded residual: in relative coordinates the forward dynamics has
# no kinematic singularity (the mass matrix stays positive definite).
# expect: completed
name: folded_arm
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
    modes: 1
    alpha: {initial_deg: 90, mode: free}
  - joint: {mass: 20, rotor_inertia: 10, stiffness: 1e4}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    modes: 1
    alpha: {initial_deg: 179, mode: free}
simulation: {t_end: 100, output_dt: 0.1, integrator: bdf, rtol: 1e-10}
