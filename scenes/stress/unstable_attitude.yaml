# Stress: the platform at the local horizontal (pitch -90 deg) without control, disturbed by
# 1 deg: an unstable equilibrium (growth rate sqrt(3) n0).  Expected: completes; the pitch leaves
# -90 deg and tumbles through the local vertical within the orbit while the energy is conserved.
# expect: completed
name: unstable_attitude
environment: {type: orbit, altitude: 400e3, gravity: gradient}
platform:
  mass: 120000
  length: 120
  EI: 5.5e8
  modes: 1
  pitch: {initial_deg: -89, mode: free}
base: {s: {initial: 0, mode: locked}}
units:
  - joint: {mass: 20, rotor_inertia: 10, stiffness: 1e4}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    deployable: {mass: 200, length: 7.5, EI: 5.5e5}
    modes: 1
    alpha: {initial_deg: 90, mode: locked}
    length: {initial: 10, mode: locked}
simulation: {t_end: 5554, output_dt: 5, integrator: bdf, rtol: 1e-10}
