# expect-key: control.vibration.q
# why: the LQR's weights are > 0 (a zero weight leaves the flexible coordinates undamped).
platform:
  mass: 120000
  length: 120
  EI: 5.5e8
  modes: 1
  pitch: {initial_deg: -89, mode: actuated}
control:
  settling_time: 20
  vibration: {type: lqr, q: 0}
  coordinates:
    pitch: {desired_deg: -90}
