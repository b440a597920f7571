# expect-key: units[0].slewing.GJ
# why: a twisting unit needs each segment's torsional rigidity GJ.
model: spatial
environment: {type: ground, gravity: none}
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5, torsional_inertia: 0.5}
    torsion_modes: 1
