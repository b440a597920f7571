# expect-key: units[0].modes
# why: the planar stress scene slew_30s as spatial with 3 bending modes: the telescopic kernel catalogue
# holds modes 0..2 (generated::kMaxSpatialTeleModes), refused at load.
model: spatial
environment: {type: ground, gravity: none}
units:
  - joint: {mass: 20, rotor_inertia: 10, stiffness: rigid}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    deployable: {mass: 200, length: 7.5, EI: 5.5e5}
    modes: 3
    alpha: {initial_deg: 0, mode: ramps, ramps: [[1, 30, 360]]}
    length: {initial: 15, mode: locked}
