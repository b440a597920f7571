# Case 4 (paper Fig. 7; MODEL.md §7): a three-phase maneuver of a two-unit manipulator, both
# units fully retracted (l = 7.5 m) throughout: (1) both joints slew until the arm is straight
# and normal to the platform, (2) the base translates, (3) both joints slew until the end point
# reaches the platform.  Chosen here (the figure's time history is not in the text):
#   - start: base at s = 20 m, alpha_1 = 0 (along the platform), alpha_2 = 90 deg;
#   - phase 1, t = 0-100 s:   alpha_1 0 -> 90 deg, alpha_2 90 -> 0 deg (straight, normal);
#   - phase 2, t = 150-250 s: s 20 -> -20 m;
#   - phase 3, t = 300-400 s: alpha_1 90 -> 60 deg, alpha_2 0 -> -120 deg: the end point at
#     7.5 (sin 60 - sin 60) = 0 m from the platform axis, 7.5 m ahead of the base;
#   - flexible joints K = 1e4 N m/rad, one mode per link, 600 s in all.
name: case4
environment: {type: orbit, altitude: 400e3, gravity: gradient}
platform:
  mass: 120000
  length: 120
  EI: 5.5e8
  modes: 1
  pitch: {initial_deg: 0, mode: free}
base:
  s: {initial: 20, mode: ramps, ramps: [[150, 100, -40]]}
units:
  - joint: {mass: 20, rotor_inertia: 10, stiffness: 1e4}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    deployable: {mass: 200, length: 7.5, EI: 5.5e5}
    modes: 1
    alpha: {initial_deg: 0, mode: ramps, ramps: [[0, 100, 90], [300, 100, -30]]}
    length: {initial: 7.5, mode: locked}
  - joint: {mass: 20, rotor_inertia: 10, stiffness: 1e4}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    deployable: {mass: 200, length: 7.5, EI: 5.5e5}
    modes: 1
    alpha: {initial_deg: 90, mode: ramps, ramps: [[0, 100, -90], [300, 100, -120]]}
    length: {initial: 7.5, mode: locked}
simulation: {t_end: 600, output_dt: 0.5, integrator: bdf, rtol: 1e-10}
