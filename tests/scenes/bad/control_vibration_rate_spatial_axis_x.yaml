# expect-key: control.vibration
# why: a joint about x twists the arm: neither bending plane's root moment is collocated with its torque, so rate feedback has nothing to feed back.
model: spatial
environment: {type: ground, gravity: none}
units:
  - joint: {axis: x, rotor_inertia: 20000}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    modes: 1
    alpha: {initial_deg: 0, mode: actuated}
control:
  settling_time: 0.1
  vibration: {type: rate_feedback, gain: 4}
  coordinates:
    alpha_1: {desired_deg: 0, ramps: [[0, 1.0, 5]]}
simulation: {t_end: 8, output_dt: 0.01, integrator: bdf, rtol: 1e-10}
