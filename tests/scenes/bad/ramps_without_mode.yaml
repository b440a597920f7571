# expect-key: units[0].alpha.ramps
# why: ramps are given only with mode ramps (alpha is locked by default).
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    alpha: {ramps: [[0, 10, 30]]}
