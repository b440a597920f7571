# expect-key: control.coordinates.pitch.u_max
# why: an actuator limit u_max is > 0.
platform:
  mass: 120000
  length: 120
  EI: 5.5e8
  modes: 1
  pitch: {initial_deg: -89, mode: actuated}
control:
  settling_time: 20
  coordinates:
    pitch: {desired_deg: -90, u_max: 0}
