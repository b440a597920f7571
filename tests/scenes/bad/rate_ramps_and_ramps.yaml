# expect-key: units[0].alpha.rate_ramps
# why: a coordinate follows ramps of its value or of its rate, not both at once.
environment: {type: ground, gravity: none}
units:
  - slewing: {mass: 12, length: 10, EI: 14000}
    alpha: {mode: ramps, ramps: [[0, 5, 90]], rate_ramps: [[6, 15, 343.77]]}
