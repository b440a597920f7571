# expect-key: control.coordinates
# why: a control section controls at least one coordinate.
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
control:
  settling_time: 20
  coordinates: {}
