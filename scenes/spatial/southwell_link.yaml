# Southwell's spinning cantilever (SPATIAL.md S7, issue 25): the paper's 7.5 m slewing segment
# (200 kg, EI 5.5e5 N m^2: scenes/case1.yaml) on a ground joint about z, normal to the link, one
# bending mode in each plane and the geometric stiffening of MODEL.md §2a.  alpha is specified:
# a sine ramp of its rate from rest to Omega = 3 rad/s (171.887 deg/s) in 5 s, then that rate.
# From then on the lag (in-plane, delta_1_1) and flap (out-of-plane, delta_w_1_1) modes vibrate at
# lag^2 = w0^2 + 0.1933 Omega^2 and flap^2 = w0^2 + 1.1933 Omega^2, w0 = 8.977 rad/s (9.073 and
# 9.556 rad/s at 3 rad/s); without stiffening flap = w0 and lag^2 = w0^2 - Omega^2.  The small
# initial deflections start both modes; the spin-up adds to the lag's.
# tests/spatial_runs_test.cpp checks these frequencies from the run's --full columns, and from
# `flexsim modes` of the spinning state (a free joint started at Omega under a rotor of 1e16 kg m^2,
# and this scene with modal dampers through `flexsim modes --at 60`).
name: southwell_link
model: spatial
environment: {type: ground, gravity: none}
units:
  - joint: {axis: z, mass: 20, rotor_inertia: 10}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5, stiffening: true}
    modes: 1
    modes_w: 1
    deflection: {initial: [0.01]}
    deflection_w: {initial: [0.01]}
    alpha: {initial_deg: 0, mode: ramps, rate_ramps: [[0, 5, 171.88733853924697]]}
simulation: {t_end: 15, output_dt: 0.002, integrator: dopri5, rtol: 1e-11}
# a flexible unit's deflected points are not sampled into geometry.bin yet: none written
output: {geometry_points: 0, full: true}
