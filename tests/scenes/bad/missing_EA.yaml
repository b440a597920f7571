# expect-key: units[0].slewing.EA
# why: longitudinal modes need the axial rigidity EA of every segment of the unit.
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    longitudinal_modes: 1
