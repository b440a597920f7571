# expect-key: units[0].modes
# why: the planar stress scene slew_30s as spatial: the recursion that runs a scene has no flexible telescopic
# unit yet (the dense reference has), refused at load.
model: spatial
environment: {type: ground, gravity: none}
units:
  - joint: {mass: 20, rotor_inertia: 10, stiffness: rigid}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    deployable: {mass: 200, length: 7.5, EI: 5.5e5}
    modes: 1
    alpha: {initial_deg: 0, mode: ramps, ramps: [[1, 30, 360]]}
    length: {initial: 15, mode: locked}
