# expect-key: units[0].alpha.ramps[1]
# why: the slew's second ramp takes alpha from 30 to 100 deg, beyond its limits_deg [-90, 90].
environment: {type: ground, gravity: none}
units:
  - slewing: {mass: 20, length: 2, EI: 1e4}
    alpha: {mode: ramps, limits_deg: [-90, 90], ramps: [[0, 1, 30], [2, 1, 70]]}
