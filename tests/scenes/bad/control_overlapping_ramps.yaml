# expect-key: control.coordinates.alpha_1.ramps[1]
# why: the ramps of a desired profile follow the rules of a coordinate's ramps: in order, not overlapping.
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    alpha: {mode: actuated}
control:
  settling_time: 20
  coordinates:
    alpha_1:
      desired_deg: 0
      ramps:
        - [0, 10, 5]
        - [8, 10, 5]
