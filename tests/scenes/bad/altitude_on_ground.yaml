# expect-key: environment.altitude
# why: an altitude belongs to orbit scenes.
environment: {type: ground, altitude: 400e3}
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}
