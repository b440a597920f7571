# Case 3 (paper Fig. 6; MODEL.md §7): a three-phase maneuver of a one-unit manipulator:
# (1) slew and deployment together, (2) translation of the base with the unit fully deployed
# and normal to the platform, (3) slew and partial retrieval.  No payload, no dissipation.
# Chosen here (the figure's time history is not in the text):
#   - start: base at the platform's centre (s = 0), alpha = 0 (along the platform), l = 7.5 m;
#   - phase 1, t = 0-100 s:   alpha 0 -> 90 deg and l 7.5 -> 15 m (fully deployed, normal);
#   - phase 2, t = 150-250 s: s 0 -> 40 m;
#   - phase 3, t = 300-400 s: alpha 90 -> 150 deg and l 15 -> 10 m (partly retracted);
#   - 600 s in all, so that the residual vibration after the maneuver shows.
name: case3
environment: {type: orbit, altitude: 400e3, gravity: gradient}
platform:
  mass: 120000
  length: 120
  EI: 5.5e8
  modes: 1
  pitch: {initial_deg: 0, mode: free}
base:
  s: {initial: 0, mode: ramps, ramps: [[150, 100, 40]]}
units:
  - joint: {mass: 20, rotor_inertia: 10, stiffness: 1e4}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    deployable: {mass: 200, length: 7.5, EI: 5.5e5}
    modes: 1
    alpha: {initial_deg: 0, mode: ramps, ramps: [[0, 100, 90], [300, 100, 60]]}
    length: {initial: 7.5, mode: ramps, ramps: [[0, 100, 7.5], [300, 100, -5]]}
simulation: {t_end: 600, output_dt: 0.5, integrator: bdf, rtol: 1e-10}
