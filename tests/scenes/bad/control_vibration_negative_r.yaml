# expect-key: control.vibration.r
# why: the LQR's input weight is > 0 (R must be positive definite).
platform:
  mass: 120000
  length: 120
  EI: 5.5e8
  modes: 1
  pitch: {initial_deg: -89, mode: actuated}
control:
  settling_time: 20
  vibration: {type: lqr, r: -1}
  coordinates:
    pitch: {desired_deg: -90}
