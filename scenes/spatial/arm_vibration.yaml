# Vibration suppression on the spatial model (docs/control.md, "Vibration suppression", issue 27):
# tests/scenes/shaping/slew.yaml's one-mode ground arm (7.5 m, 200 kg, EI 5.5e5, rotor 2e4 kg m^2)
# on a joint about y, so that the 5 deg slew over 1 s turns the arm out of the x-y plane and rings
# its w bending (the x-z plane, about 1.43 Hz held), tracked tightly (omega_c = 58 rad/s).  Its
# v bending (the x-y plane) is not reached by the joint.  Rate feedback of the root moment about
# the joint's axis (the w plane's) damps the ringing; tests/spatial_vibration_test.cpp.
name: arm_vibration
model: spatial
environment: {type: ground, gravity: none}
units:
  - joint: {axis: y, rotor_inertia: 20000}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    modes: 1
    alpha: {initial_deg: 0, mode: actuated}
control:
  settling_time: 0.1
  vibration: {type: rate_feedback, gain: 4}
  coordinates:
    alpha_1: {desired_deg: 0, ramps: [[0, 1.0, 5]]}
simulation: {t_end: 8, output_dt: 0.01, integrator: bdf, rtol: 1e-10}
