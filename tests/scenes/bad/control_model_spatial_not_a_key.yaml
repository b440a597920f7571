# expect-key: control.model.platform.hub.masss
# why: a KEY_PATH of control.model on a spatial scene must name a key the scene takes (here a misspelt hub mass).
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
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    alpha: {initial_deg: 0, mode: actuated}
control:
  settling_time: 4
  model:
    platform.hub.masss: 600
  coordinates:
    alpha_1: {desired_deg: 0}
