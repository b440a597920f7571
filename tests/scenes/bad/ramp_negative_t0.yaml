# expect-key: units[0].alpha.ramps[0]
# why: a ramp cannot start before t = 0.
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    alpha: {mode: ramps, ramps: [[-1, 10, 30]]}
