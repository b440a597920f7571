# expect-key: control.model
# why: the controller's own model (control.model) is built as a planar model: planar scenes only so far.
model: spatial
environment: {type: free}
platform:
  mass: 2000
  length: 10
  EI: 5.5e8
  modes: 0
  pitch: {initial_deg: 3, mode: actuated}
units:
  - joint: {axis: y, mass: 20}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    alpha: {initial_deg: 0, mode: actuated}
control:
  settling_time: 4
  model:
    units[0].slewing.mass: 250
  coordinates:
    alpha_1: {desired_deg: 0}
