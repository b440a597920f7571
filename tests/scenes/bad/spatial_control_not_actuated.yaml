# expect-key: control.coordinates.roll
# why: only an actuated coordinate can be controlled (a spatial free platform's roll is free by default).
model: spatial
environment: {type: free}
platform:
  mass: 2000
  length: 10
  EI: 5.5e8
  modes: 0
  hub: {mass: 500, inertia: [800, 600, 600]}
units:
  - joint: {axis: y}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    alpha: {initial_deg: 0, mode: actuated}
control:
  settling_time: 4
  coordinates:
    alpha_1: {desired_deg: 10}
    roll: {desired_deg: 0}
