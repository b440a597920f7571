# Stress: fast_slew_3s (a full 360 deg slew of the fully deployed 15 m unit in 3 s, peak rate
# 4.2 rad/s, about twice its first bending frequency of 2.2 rad/s) with the geometric stiffening
# of MODEL.md §2a on both segments.  Stiffening does not rescue this maneuver: the slew's angular
# acceleration (4.4 rad/s^2 at its peak, at a load frequency 2 pi/3 s = 2.1 rad/s next to the
# bending mode) alone drives the tip to metres before the spin is fast enough for the
# centrifugal tension to matter (-2.9 m at 1.5 s, as without stiffening).  At about 6 m on the
# 15 m arm (40 % of its length) the second-order foreshortening terms turn the mass block M~
# singular: the multiplier solver (`solver: multipliers`) stops there, at t = 1.67 s.  The
# articulated solver (auto) needs only the free modal block definite and runs on to the end:
# every integrator completes, energy balanced, with the same tip maximum of 39.86 m at 3.7 s,
# 2.7 times the arm's length, and the validity warnings (slope to 3.7 rad) over 80 % of the
# run: the truncated second-order model integrated faithfully far outside its range, not a
# bounded maneuver (docs/stress.md).  The spin-up of the same unit to the same rate in 15 s
# (spin_up_15m.yaml) stays bounded.
# expect: completed
name: fast_slew_3s_stiffened
environment: {type: ground, gravity: none}
units:
  - joint: {mass: 20, rotor_inertia: 10, stiffness: rigid}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5, stiffening: true}
    deployable: {mass: 200, length: 7.5, EI: 5.5e5, stiffening: true}
    modes: 1
    alpha: {initial_deg: 0, mode: ramps, ramps: [[1, 3, 360]]}
    length: {initial: 15, mode: locked}
simulation: {t_end: 7, output_dt: 0.01, integrator: bdf, rtol: 1e-10}
