# expect-key: units[0].alpha.rate_ramps[0]
# why: a rate ramp is [t0, duration, delta_rate], three numbers.
environment: {type: ground, gravity: none}
units:
  - slewing: {mass: 12, length: 10, EI: 14000}
    alpha: {mode: ramps, rate_ramps: [[0, 15]]}
