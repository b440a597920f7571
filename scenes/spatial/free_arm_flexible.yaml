# scenes/spatial/free_arm_3.yaml's free 3-unit arm with flexible units (issue 25): mixed joint axes
# (z, y and an oblique one), every unit of fixed length (a flexible telescopic unit is not
# modelled yet) with one bending mode in each plane, one twist mode and the geometric stiffening
# of MODEL.md §2a; a sine ramp on joint 1, a constant torque on joint 2, no dissipation (no
# damper, no modal damping). Nothing acts from outside: the angular momentum H about the mass
# centre stays constant and E - E0 - W is integration error only
# (tests/spatial_runs_test.cpp: FreeFlexibleArmKeepsItsAngularMomentum).
name: free_arm_flexible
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
    slewing: {mass: 200, length: 7.5, EI: 5.5e5, GJ: 1e4, torsional_inertia: 0.5, stiffening: true}
    modes: 1
    modes_w: 1
    torsion_modes: 1
    deflection: {initial: [0.02]}
    deflection_w: {initial: [-0.01]}
    alpha: {initial_deg: 0, mode: ramps, ramps: [[1, 20, 60], [40, 20, -30]]}
  - joint: {axis: y, mass: 10, rotor_inertia: 5}
    slewing: {mass: 100, length: 5, EI: 5e4, GJ: 5e3, torsional_inertia: 0.3, stiffening: true}
    modes: 1
    modes_w: 1
    torsion_modes: 1
    twist: {initial: [0.01]}
    alpha: {initial_deg: 20, mode: actuated, torque: 15}
  - joint: {axis: [0.3, -0.5, 0.8], mass: 5}
    slewing: {mass: 40, length: 3, EI: 1e4, GJ: 1e3, torsional_inertia: 0.1, stiffening: true}
    modes: 1
    modes_w: 1
    torsion_modes: 1
    payload: {mass: 30, inertia: [2, 1, 1]}
    alpha: {initial_deg: -10, rate_deg: 3, mode: free}
simulation: {t_end: 100, output_dt: 0.5, integrator: rk8, rtol: 1e-12}
# a flexible unit's deflected points are not sampled into geometry.bin yet: none written
output: {geometry_points: 0}
