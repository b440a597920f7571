# expect-key: control.shaping
# why: the shaper convolves the desired profiles' ramps; a step in the desired value is not shaped.
environment: {type: ground, gravity: none}
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    modes: 1
    alpha: {initial_deg: 0, mode: actuated}
control:
  settling_time: 0.1
  shaping: {type: zv, mode: auto}
  coordinates:
    alpha_1: {desired_deg: 5}
