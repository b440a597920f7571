# expect-key: control.shaping
# why: a shaper shapes the controlled coordinates' desired profiles, and none is controlled.
environment: {type: ground, gravity: none}
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    modes: 1
    alpha: {initial_deg: 0, mode: actuated}
control:
  settling_time: 0.1
  shaping: {type: zv, mode: auto}
  coordinates: {}
