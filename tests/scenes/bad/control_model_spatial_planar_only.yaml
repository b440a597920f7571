# expect-key: control.model
# why: the controller's model of a spatial scene is a spatial model: a change only the planar model takes (longitudinal modes) is refused.
model: spatial
environment: {type: free}
platform:
  mass: 2000
  length: 10
  EI: 5.5e8
  modes: 0
  pitch: {initial_deg: 3, mode: actuated}
  hub: {mass: 500, inertia: [800, 600, 600]}
units:
  - joint: {axis: y, mass: 20}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5, EA: 1e8}
    alpha: {initial_deg: 0, mode: actuated}
control:
  settling_time: 4
  model:
    units[0].longitudinal_modes: 1
  coordinates:
    alpha_1: {desired_deg: 0}
