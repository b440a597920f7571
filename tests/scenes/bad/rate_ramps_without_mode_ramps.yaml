# expect-key: units[0].alpha.rate_ramps
# why: rate ramps are the profile of a specified coordinate: they need mode: ramps.
environment: {type: ground, gravity: none}
units:
  - slewing: {mass: 12, length: 10, EI: 14000}
    alpha: {mode: locked, rate_ramps: [[0, 15, 343.77]]}
