# expect-key: units[0].joint.mass
# why: a joint mass may be 0 but not negative.
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
units:
  - joint: {mass: -1}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
