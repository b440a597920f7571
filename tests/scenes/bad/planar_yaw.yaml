# expect-key: platform.yaw
# why: yaw is a coordinate of the spatial model only; a planar platform pitches.
platform:
  mass: 120000
  length: 120
  EI: 5.5e8
  modes: 0
  yaw: {initial_deg: 1}
