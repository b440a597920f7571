# expect-key: control.vibration
# why: the LQR of control.vibration damps flexible coordinates, and a rigid platform has none.
platform:
  mass: 120000
  length: 120
  EI: 5.5e8
  modes: 0
  pitch: {initial_deg: -89, mode: actuated}
control:
  settling_time: 20
  vibration: {type: lqr}
  coordinates:
    pitch: {desired_deg: -90}
