# The Kane-Ryan-Banerjee spin-up beam (J. Guidance 1987; MODEL.md §2a): a 10 m cantilever,
# rho A = 1.2 kg/m, EI = 14 000 N m^2, on a rigid hub at the origin, spun up from rest to
# Omega_s = 6 rad/s in T = 15 s by Omega(t) = (Omega_s/T)(t - (T/2 pi) sin(2 pi t/T)), then held
# at that rate: alpha follows a sine ramp of its *rate* (rate_ramps, in deg/s: 6 rad/s =
# 343.77467707849394 deg/s).  The first bending frequency is 1.8751^2 sqrt(EI/(rho A L^4)) = 3.80 rad/s:
# the final rate is 1.6 times it.  With the geometric stiffening of MODEL.md §2a the tip's
# deflection relative to the rotating frame dips to about -0.574 m during the spin-up and
# returns near zero; without it (`stiffening: false`) the small-slope model diverges once the
# rate passes the bending frequency (docs/accuracy.md, tests/stiffening_test.cpp).  Four modes
# (the minimum converges from 1 to 4: docs/accuracy.md): with four the second-order terms turn
# M~ indefinite at a tip deflection of 0.37 m, which stops `solver: multipliers`; the default
# articulated solver needs only the constant modal block definite (the hub is prescribed).
name: spinup_beam
environment: {type: ground, gravity: none}
units:
  - slewing: {mass: 12, length: 10, EI: 14000, stiffening: true}
    modes: 4
    alpha: {initial_deg: 0, mode: ramps, rate_ramps: [[0, 15, 343.77467707849394]]}
simulation: {t_end: 30, output_dt: 0.05, integrator: bdf, rtol: 1e-10}
