# expect-key: units[0].alpha.ramps[1]
# why: the second ramp starts at t = 5 s, before the first one (0..10 s) ends.
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    alpha:
      mode: ramps
      ramps:
        - [0, 10, 30]
        - [5, 10, 30]
