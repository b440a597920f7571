# expect-key: units
# why: units is a list, even for one unit.
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
units:
  slewing: {mass: 200, length: 7.5, EI: 5.5e5}
