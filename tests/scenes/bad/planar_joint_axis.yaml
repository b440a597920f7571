# expect-key: units[0].joint.axis
# why: the joint axis is a key of the spatial model; a planar joint turns about z only.
environment: {type: ground, gravity: none}
units:
  - joint: {axis: y}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
