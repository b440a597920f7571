# expect-key: units[0].joint.axis
# why: an axis given by numbers takes three of them.
model: spatial
environment: {type: ground, gravity: none}
units:
  - joint: {axis: [1, 0]}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
