# Stress: the fully deployed 15 m unit of fast_slew_3s spun up from rest to 240 deg/s (4.19 rad/s,
# the peak rate of fast_slew_3s and 1.9 times the unit's first bending frequency, 2.2 rad/s) over
# 15 s by a sine ramp of the rate (rate_ramps), then held there, with the geometric stiffening of
# MODEL.md §2a on both segments.  The centrifugal tension holds the tip: it dips during the
# spin-up (the angular acceleration's load) and rings down to centimetres at the constant rate.
# Without stiffening the same run diverges (docs/stress.md).
# Expected: the run completes with finite outputs and a bounded tip deflection.
# expect: completed
name: spin_up_15m
environment: {type: ground, gravity: none}
units:
  - joint: {mass: 20, rotor_inertia: 10, stiffness: rigid}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5, stiffening: true}
    deployable: {mass: 200, length: 7.5, EI: 5.5e5, stiffening: true}
    modes: 1
    alpha: {initial_deg: 0, mode: ramps, rate_ramps: [[1, 15, 240]]}
    length: {initial: 15, mode: locked}
simulation: {t_end: 30, output_dt: 0.01, integrator: bdf, rtol: 1e-10}
