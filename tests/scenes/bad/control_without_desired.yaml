# expect-key: control.coordinates.pitch.desired_deg
# why: every controlled coordinate states its desired value.
platform:
  mass: 120000
  length: 120
  EI: 5.5e8
  modes: 1
  pitch: {initial_deg: -89, mode: actuated}
control:
  settling_time: 20
  coordinates:
    pitch: {kp: 1, kv: 2}
