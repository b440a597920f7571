# expect-key: model
# why: a scene's model is planar or spatial.
model: spacial
environment: {type: ground, gravity: none}
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}
