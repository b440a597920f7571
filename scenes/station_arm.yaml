# A seven-joint arm on a large flexible platform in the manner of the space station's arm (issue 26):
# shoulder roll-yaw-pitch, elbow pitch, wrist pitch-yaw-roll; two 7.1 m carbon-fibre booms bending
# in both planes and twisting, short rigid offsets between the joints, a 4 t payload. The platform
# is a 108 m truss of 420 t bending in both planes, in a 400 km orbit under the gravity gradient,
# its axis along the local vertical (x_1 radial, y_1 along track, z_1 the orbit normal), pitch, roll
# and yaw free; a hub gives it the inertia about its own axis that a free yaw needs (SPATIAL.md S2).
#
# The arm hangs at s = 20 m. The shoulder yaw (about z) turns it to along track at 90 deg; the
# shoulder pitch then turns about the radial axis: its slew of 30 deg, with the elbow's 40 deg and
# the yaw's -20 deg over 20 s (sine ramps), swings the booms and the payload out of the orbit plane.
# What moves and why: docs/spatial.md, "The station arm".
name: station_arm
model: spatial
environment: {type: orbit, altitude: 400e3, gravity: gradient}
platform:
  mass: 4.2e5                                     # kg
  length: 108                                     # m
  # the truss's rigidities, chosen for its lowest bending frequencies: a free-free beam of line
  # mass 420 t / 108 m = 3890 kg/m has omega_1 = 4.730^2 sqrt(EI / (rho L^4)), 0.97 rad/s (0.15 Hz)
  # at EI = 1e9 and 1.19 rad/s (0.19 Hz) at 1.5e9: the order commonly given for the space
  # station's first structural modes (about 0.1-0.2 Hz; an estimate, not a measured value of its
  # truss); one mode in each plane, undamped as the booms
  EI: 1.0e9                                       # N m^2, bending along y_1 (in the orbit plane)
  EI_w: 1.5e9                                     # along z_1 (out of it)
  modes: 1
  modes_w: 1
  hub: {mass: 0, inertia: [1.0e8, 0, 0]}          # kg m^2 about the truss's own axis
base:
  s: {initial: 20, mode: locked}
units:
  - joint: {axis: x, mass: 100, rotor_inertia: 5}                 # shoulder roll
    slewing: {mass: 40, length: 0.6, EI: 1e9}
    alpha: {initial_deg: 0, mode: locked}
  - joint: {axis: z, mass: 100, rotor_inertia: 5}                 # shoulder yaw
    slewing: {mass: 40, length: 0.6, EI: 1e9}
    alpha: {initial_deg: 90, mode: ramps, ramps: [[10, 20, -20]]}
  - joint: {axis: y, mass: 100, rotor_inertia: 5}                 # shoulder pitch, boom 1
    slewing: {mass: 300, length: 7.1, EI: 2.1e7, GJ: 1.4e6, torsional_inertia: 1.15, stiffening: true}
    modes: 2
    modes_w: 2
    torsion_modes: 1
    alpha: {initial_deg: 0, mode: ramps, ramps: [[10, 20, 30]]}
  - joint: {axis: y, mass: 100, rotor_inertia: 5}                 # elbow pitch, boom 2
    slewing: {mass: 300, length: 7.1, EI: 2.1e7, GJ: 1.4e6, torsional_inertia: 1.15, stiffening: true}
    modes: 2
    modes_w: 2
    torsion_modes: 1
    alpha: {initial_deg: -120, mode: ramps, ramps: [[10, 20, 40]]}
  - joint: {axis: y, mass: 100, rotor_inertia: 5}                 # wrist pitch
    slewing: {mass: 40, length: 0.6, EI: 1e9}
    alpha: {initial_deg: 60, mode: locked}
  - joint: {axis: z, mass: 100, rotor_inertia: 5}                 # wrist yaw
    slewing: {mass: 40, length: 0.6, EI: 1e9}
    alpha: {initial_deg: 0, mode: locked}
  - joint: {axis: x, mass: 100, rotor_inertia: 5}                 # wrist roll
    slewing: {mass: 40, length: 0.6, EI: 1e9}
    payload: {mass: 4000, inertia: [2000, 3000, 3000]}
    alpha: {initial_deg: 0, mode: locked}
simulation: {t_end: 200, output_dt: 0.5, integrator: bdf, rtol: 1e-8}
