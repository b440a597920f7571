# expect-key: base.mass
# why: the base mass may be 0 but not negative.
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
base: {mass: -5}
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}
