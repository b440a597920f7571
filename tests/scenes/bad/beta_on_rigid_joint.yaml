# expect-key: units[0].beta
# why: a rigid joint (the default) has no joint deflection beta.
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    beta: {initial_deg: 1}
