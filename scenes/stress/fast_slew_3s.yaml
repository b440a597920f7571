# Stress: a full 360 deg slew of a flexible, fully deployed unit in 3 s (sine ramp: peak rate
# 4.2 rad/s).  The paper's model has no geometric (centrifugal) stiffening: a spinning
# beam's effective stiffness falls by the spin rate squared, and above its first bending
# frequency (here 2.2 rad/s for the 15 m unit) the linearised deflection is unstable.
# Expected: the run completes with finite outputs, but the tip deflection grows far beyond the
# small-deflection range (to kilometres) while the spin rate exceeds the bending frequency: the
# model, not the integrator, stops being valid there (docs/stress.md).
# expect: completed
name: fast_slew_3s
environment: {type: ground, gravity: none}
units:
  - joint: {mass: 20, rotor_inertia: 10, stiffness: rigid}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    deployable: {mass: 200, length: 7.5, EI: 5.5e5}
    modes: 1
    alpha: {initial_deg: 0, mode: ramps, ramps: [[1, 3, 360]]}
    length: {initial: 15, mode: locked}
simulation: {t_end: 7, output_dt: 0.01, integrator: bdf, rtol: 1e-10}
