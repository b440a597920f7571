# expect-key: units[0].length.ramps[1]
# why: the second ramp takes the length from 14 m to 16 m, beyond L_s + L_d = 15 m.
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    deployable: {mass: 200, length: 7.5, EI: 5.5e5}
    length:
      initial: 10
      mode: ramps
      ramps:
        - [0, 10, 4]
        - [20, 10, 2]
