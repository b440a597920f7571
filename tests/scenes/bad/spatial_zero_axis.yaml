# expect-key: units[1].joint.axis
# why: a joint axis of three zeros has no direction (spatial::Model::build's rule, with the scene's line).
model: spatial
environment: {type: ground, gravity: none}
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}
  - joint: {axis: [0, 0, 0]}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
