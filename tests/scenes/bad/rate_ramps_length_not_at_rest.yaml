# expect-key: units[0].length.rate_ramps[0]
# why: a rate ramp that leaves the length moving would run it out of its range [7.5, 15] m.
environment: {type: ground, gravity: none}
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    deployable: {mass: 200, length: 7.5, EI: 5.5e5}
    length: {initial: 10, mode: ramps, rate_ramps: [[0, 5, 0.2]]}
