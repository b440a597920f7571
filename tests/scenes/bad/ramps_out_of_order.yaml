# expect-key: platform.pitch.ramps[1]
# why: ramps of one coordinate are listed in time order.
platform:
  mass: 120000
  length: 120
  EI: 5.5e8
  modes: 1
  pitch:
    mode: ramps
    ramps: [[50, 10, 5], [10, 10, 5]]
