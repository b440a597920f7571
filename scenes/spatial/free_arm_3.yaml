# A free-floating platform carrying a 3-unit rigid arm with mixed joint axes (z, y and an oblique
# one), a sine ramp on joint 1 and a constant torque on joint 2, no dissipation (no damper, no
# modal damping): nothing acts from outside, so the angular momentum H about the mass centre and
# the momentum stay constant and E - E0 - W is integration error only (issue 25's check).
# The platform's roll and yaw are free (the spatial default); the hub adds the inertia about the
# platform's own axis that a free yaw needs (J_x > 0: the line-mass beam has none).
name: free_arm_3
model: spatial
environment: {type: free}
platform:
  mass: 2000                                   # kg
  length: 10                                   # m
  EI: 5.5e8
  modes: 0
  pitch: {initial_deg: 5}                      # free; inertial in a free scene
  hub: {mass: 500, inertia: [800, 600, 600]}   # kg, kg m^2 (J_x, J_y, J_z)
base:
  s: {initial: 5, mode: locked}                # unit 1 at the platform's +x end
units:
  - joint: {axis: z, mass: 20, rotor_inertia: 10}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    alpha: {initial_deg: 0, mode: ramps, ramps: [[1, 20, 60], [40, 20, -30]]}
  - joint: {axis: y, mass: 10, rotor_inertia: 5}
    slewing: {mass: 100, length: 5, EI: 5.5e5}
    deployable: {mass: 50, length: 4, EI: 5.5e5}
    length: {initial: 6, mode: ramps, ramps: [[10, 30, 2.5]]}
    alpha: {initial_deg: 20, mode: actuated, torque: 15}
  - joint: {axis: [0.3, -0.5, 0.8], mass: 5}
    slewing: {mass: 40, length: 3, EI: 1e5}
    payload: {mass: 30, inertia: [2, 1, 1]}
    alpha: {initial_deg: -10, rate_deg: 3, mode: free}
# dopri5: H to 3.4e-12 of |H| over the 100 s at rtol 1e-12 (bdf 1.9e-9, adams 1.3e-9: their global error)
simulation: {t_end: 100, output_dt: 0.1, integrator: dopri5, rtol: 1e-12}
