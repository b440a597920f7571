# expect-key: units[0].slewing.mass
# why: .nan is not a finite number.
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
units:
  - slewing: {mass: .nan, length: 7.5, EI: 5.5e5}
