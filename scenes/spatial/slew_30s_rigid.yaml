# The planar stress scene slew_30s (scenes/stress/: a full 360 deg slew of a fully deployed unit
# in 30 s, peak rate 0.42 rad/s) written as spatial: every joint about z (the default), nothing
# out of the plane, so a run must give the planar outputs with every out-of-plane column zero
# (SPATIAL.md S7).  Rigid (modes: 0) where the planar scene has one mode: the rigid telescopic
# unit's run (the flexible one with 3 modes, past the telescopic kernel catalogue, is refused at
# units[0].modes: tests/scenes/bad/spatial_flexible_unit.yaml).
name: slew_30s_rigid
model: spatial
environment: {type: ground, gravity: none}
units:
  - joint: {mass: 20, rotor_inertia: 10, stiffness: rigid}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    deployable: {mass: 200, length: 7.5, EI: 5.5e5}
    modes: 0
    alpha: {initial_deg: 0, mode: ramps, ramps: [[1, 30, 360]]}
    length: {initial: 15, mode: locked}
simulation: {t_end: 35, output_dt: 0.01, integrator: bdf, rtol: 1e-10}
