# expect-key: environment.gravity
# why: the gravity gradient belongs to orbit scenes.
environment: {type: ground, gravity: gradient}
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}
