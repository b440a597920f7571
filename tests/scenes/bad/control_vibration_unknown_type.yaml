# expect-key: control.vibration.type
# why: a vibration controller's type is one the simulator has (lqr, rate_feedback).
platform:
  mass: 120000
  length: 120
  EI: 5.5e8
  modes: 1
  pitch: {initial_deg: -89, mode: actuated}
control:
  settling_time: 20
  vibration: {type: pid}
  coordinates:
    pitch: {desired_deg: -90}
