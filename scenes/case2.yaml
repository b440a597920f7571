# Case 2 (paper Fig. 5; MODEL.md §7): effect of link and joint flexibility on the end-effector
# position of a five-unit manipulator near the platform's tip.  Joints and lengths locked, a
# platform deflection of 1 m.  The rigid comparison is case2_rigid.yaml (the same scene with
# every unit and joint rigid).  Chosen here (the figure's legend is not in the text):
#   - the base at s = 55 m ("near the tip"), every unit at l = 10 m;
#   - the locked joint angles alpha = 90, -30, 30, -30, 30 deg (a zig-zag standing off the
#     platform: the arm reaches ~45 m from its base);
#   - flexible joints K = 1e4 N m/rad, one mode per link; initial pitch 0 (local vertical);
#   - 120 s (about 22 platform vibration periods), output every 0.1 s.
name: case2
environment: {type: orbit, altitude: 400e3, gravity: gradient}
platform:
  mass: 120000
  length: 120
  EI: 5.5e8
  modes: 1
  pitch: {initial_deg: 0, mode: free}
  deflection: {initial: [1.0]}
base: {s: {initial: 55, mode: locked}}
units:
  - joint: {mass: 20, rotor_inertia: 10, stiffness: 1e4}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    deployable: {mass: 200, length: 7.5, EI: 5.5e5}
    modes: 1
    alpha: {initial_deg: 90, mode: locked}
    length: {initial: 10, mode: locked}
  - joint: {mass: 20, rotor_inertia: 10, stiffness: 1e4}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    deployable: {mass: 200, length: 7.5, EI: 5.5e5}
    modes: 1
    alpha: {initial_deg: -30, mode: locked}
    length: {initial: 10, mode: locked}
  - joint: {mass: 20, rotor_inertia: 10, stiffness: 1e4}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    deployable: {mass: 200, length: 7.5, EI: 5.5e5}
    modes: 1
    alpha: {initial_deg: 30, mode: locked}
    length: {initial: 10, mode: locked}
  - joint: {mass: 20, rotor_inertia: 10, stiffness: 1e4}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    deployable: {mass: 200, length: 7.5, EI: 5.5e5}
    modes: 1
    alpha: {initial_deg: -30, mode: locked}
    length: {initial: 10, mode: locked}
  - joint: {mass: 20, rotor_inertia: 10, stiffness: 1e4}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    deployable: {mass: 200, length: 7.5, EI: 5.5e5}
    modes: 1
    alpha: {initial_deg: 30, mode: locked}
    length: {initial: 10, mode: locked}
simulation: {t_end: 120, output_dt: 0.1, integrator: bdf, rtol: 1e-12}
