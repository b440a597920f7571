# expect-key: units[0].alpha.intial_deg
# why: `intial_deg` is an unknown key; `initial_deg` is suggested.
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    alpha: {intial_deg: 50}
