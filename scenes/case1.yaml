# Case 1 (paper Fig. 4; MODEL.md §7): response of a one-unit manipulator to the libration and
# vibration of its platform.  One unit at the platform's end, a 400 kg payload, slew and
# deployment joints locked (alpha = 50 deg, l = 10 m), initial pitch 30 deg and a platform
# deflection of 1 m at the base.  Paper values throughout; chosen here (not in the text):
#   - the base at the platform's +x end, s = 60 m (so the base deflection is the tip deflection);
#   - the joint is flexible (K = 1e4 N m/rad): "slew oscillation (beta) approaching 20 deg";
#   - one mode per flexible member, no dissipation, no longitudinal modes;
#   - one orbit of simulated time (92.6 min), BDF at rtol 1e-10.
name: case1
environment: {type: orbit, altitude: 400e3, gravity: gradient}
platform:
  mass: 120000
  length: 120
  EI: 5.5e8
  modes: 1
  pitch: {initial_deg: 30, mode: free}
  deflection: {initial: [1.0]}
base: {s: {initial: 60, mode: locked}, mass: 0}
units:
  - joint: {mass: 20, rotor_inertia: 10, stiffness: 1e4}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    deployable: {mass: 200, length: 7.5, EI: 5.5e5}
    modes: 1
    payload: {mass: 400}
    alpha: {initial_deg: 50, mode: locked}
    length: {initial: 10, mode: locked}
simulation: {t_end: 5554, output_dt: 2, integrator: bdf, rtol: 1e-10}
