# expect-key: units[0].slewing
# why: every unit has a slewing segment.
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
units:
  - joint: {mass: 20}
    modes: 1
