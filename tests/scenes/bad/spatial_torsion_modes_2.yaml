# expect-key: units[0].torsion_modes
# why: a unit twists in at most one mode (0..1).
model: spatial
environment: {type: ground, gravity: none}
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5, GJ: 1e5, torsional_inertia: 0.5}
    torsion_modes: 2
