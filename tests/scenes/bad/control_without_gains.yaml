# expect-key: control.coordinates.pitch
# why: a controlled coordinate needs a settling time (its own or the section's) or kp and kv.
platform:
  mass: 120000
  length: 120
  EI: 5.5e8
  modes: 1
  pitch: {initial_deg: -89, mode: actuated}
control:
  coordinates:
    pitch: {desired_deg: -90}
