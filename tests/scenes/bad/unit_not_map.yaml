# expect-key: units[1]
# why: each unit is a map of keys.
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}
  - 7.5
