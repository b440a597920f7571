# Stress: a full 360 deg slew of a flexible, fully deployed unit in 30 s (sine ramp: peak rate
# 0.42 rad/s).  The paper's model has no geometric (centrifugal) stiffening: a spinning
# beam's effective stiffness falls by the spin rate squared, and above its first bending
# frequency (here 2.2 rad/s for the 15 m unit) the linearised deflection is unstable.
# Expected: below the bending frequency the model holds: the run completes with small tip
# deflections (compare fast_slew_3s.yaml, which spins at twice the bending frequency);
# the 10 s slew (peak 1.3 rad/s) already bends the tip 2.3 m, 15 % of the length.
# expect: completed
name: slew_30s
environment: {type: ground, gravity: none}
units:
  - joint: {mass: 20, rotor_inertia: 10, stiffness: rigid}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    deployable: {mass: 200, length: 7.5, EI: 5.5e5}
    modes: 1
    alpha: {initial_deg: 0, mode: ramps, ramps: [[1, 30, 360]]}
    length: {initial: 15, mode: locked}
simulation: {t_end: 35, output_dt: 0.01, integrator: bdf, rtol: 1e-10}
