# expect-key: control.vibration
# why: the LQR weighs both bending planes, and a joint about y does not turn the v plane (x-y): its undamped mode is out of the inputs' reach, so no stabilizing LQR.
model: spatial
environment: {type: ground, gravity: none}
units:
  - joint: {axis: y, rotor_inertia: 20000}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    modes: 1
    alpha: {initial_deg: 0, mode: actuated}
control:
  settling_time: 0.1
  vibration: {type: lqr}
  coordinates:
    alpha_1: {desired_deg: 0, ramps: [[0, 1.0, 5]]}
simulation: {t_end: 8, output_dt: 0.01, integrator: bdf, rtol: 1e-10}
