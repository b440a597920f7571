# Fig. 8 (paper Section V; MODEL.md §5, §7): feedback-linearization control of a one-unit
# manipulator during a 10 deg slew and a 2 m deployment, with the platform at its operational
# attitude, the local horizontal (pitch -90 deg, unstable without control), disturbed by 1 deg.
# Pitch, slew angle and length are controlled; gains give a critically damped response that
# settles to 2 % in 0.004 orbit.  Chosen here (the figure's legend is not in the text):
#   - the base at the platform's centre (s = 0), the unit normal to the platform (alpha = 90 deg)
#     at l = 10 m; desired alpha = 100 deg and l = 12 m (steps), desired pitch -90 deg;
#   - flexible platform (1 mode), flexible joint (K = 1e4 N m/rad) and links (1 mode each);
#   - 0.004 orbit = 22.22 s; 0.03 orbit (167 s) of simulated time.
name: fig8
environment: {type: orbit, altitude: 400e3, gravity: gradient}
platform:
  mass: 120000
  length: 120
  EI: 5.5e8
  modes: 1
  pitch: {initial_deg: -89, mode: actuated}
base: {s: {initial: 0, mode: locked}}
units:
  - joint: {mass: 20, rotor_inertia: 10, stiffness: 1e4}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    deployable: {mass: 200, length: 7.5, EI: 5.5e5}
    modes: 1
    alpha: {initial_deg: 90, mode: actuated}
    length: {initial: 10, mode: actuated}
control:
  settling_time: 22.22
  coordinates:
    pitch: {desired_deg: -90}
    alpha_1: {desired_deg: 100}
    length_1: {desired: 12}
simulation: {t_end: 167, output_dt: 0.25, integrator: bdf, rtol: 1e-10}
