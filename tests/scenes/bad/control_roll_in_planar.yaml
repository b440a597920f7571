# expect-key: control.coordinates.roll
# why: roll is a coordinate of the spatial model's platform; a planar scene has none to control.
platform:
  mass: 120000
  length: 120
  EI: 5.5e8
  modes: 0
  pitch: {initial_deg: -89, mode: actuated}
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    alpha: {initial_deg: 90, mode: actuated}
control:
  settling_time: 20
  coordinates:
    roll: {desired_deg: 0}
