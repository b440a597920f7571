# expect-key: units[0].torsion_modes
# why: twist modes are the spatial model's (model: spatial).
environment: {type: ground, gravity: none}
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    torsion_modes: 0
