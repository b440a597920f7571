# A rigid platform in a circular 400 km orbit carrying a rigid 2-unit arm, the first joint about
# the platform's y axis, the second about z; pitch, roll and yaw free (the spatial default: z-y-x
# angles relative to the local vertical, SPATIAL.md S2), under the gravity gradient. The hub
# gives the platform the inertia about its own axis that a free yaw needs (J_x > 0).
name: orbit_platform_arm
model: spatial
environment: {type: orbit, altitude: 400e3, gravity: gradient}
platform:
  mass: 2000                                   # kg
  length: 10                                   # m
  EI: 5.5e8
  modes: 0
  pitch: {initial_deg: 2}
  roll: {initial_deg: 1}
  hub: {mass: 500, inertia: [800, 600, 600]}   # kg, kg m^2 (J_x, J_y, J_z)
base:
  s: {initial: 5, mode: locked}                # unit 1 at the platform's +x end
units:
  - joint: {axis: y, mass: 20, rotor_inertia: 10}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    alpha: {initial_deg: 0, mode: ramps, ramps: [[1, 20, 45]]}
  - joint: {axis: z, mass: 10}
    slewing: {mass: 100, length: 5, EI: 5.5e5}
    payload: {mass: 50, inertia: 2}
    alpha: {initial_deg: 30, mode: locked}
simulation: {t_end: 600, output_dt: 1, integrator: bdf, rtol: 1e-10}
