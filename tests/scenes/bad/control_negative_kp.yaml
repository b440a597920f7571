# expect-key: control.coordinates.pitch.kp
# why: a gain that is given is > 0.
platform:
  mass: 120000
  length: 120
  EI: 5.5e8
  modes: 1
  pitch: {initial_deg: -89, mode: actuated}
control:
  coordinates:
    pitch: {desired_deg: -90, kp: -1, kv: 2}
