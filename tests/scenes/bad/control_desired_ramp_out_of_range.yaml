# expect-key: control.coordinates.length_1.ramps[0]
# why: the desired length's ramp takes it from 10 m to 16 m, beyond L_s + L_d = 15 m.
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    deployable: {mass: 200, length: 7.5, EI: 5.5e5}
    length: {initial: 10, mode: actuated}
control:
  settling_time: 20
  coordinates:
    length_1:
      desired: 10
      ramps:
        - [0, 10, 6]
