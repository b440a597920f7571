# expect-key: units[0].slewing.GJ
# why: a segment's torsional rigidity is a key of the spatial model; a planar segment does not twist.
environment: {type: ground, gravity: none}
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5, GJ: 1e5}
