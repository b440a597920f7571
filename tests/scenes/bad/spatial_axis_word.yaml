# expect-key: units[0].joint.axis
# why: an axis is z, y, x or three numbers; `w` is none of them.
model: spatial
environment: {type: ground, gravity: none}
units:
  - joint: {axis: w}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
