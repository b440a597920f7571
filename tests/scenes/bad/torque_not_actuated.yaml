# expect-key: platform.pitch.torque
# why: a torque is given only with mode actuated (pitch is free by default).
platform:
  mass: 120000
  length: 120
  EI: 5.5e8
  modes: 1
  pitch: {initial_deg: 30, torque: 10}
