# expect-key: platform.hub
# why: the hub is a key of the spatial model (model: spatial), not of a planar scene.
platform:
  mass: 120000
  length: 120
  EI: 5.5e8
  modes: 0
  hub: {mass: 10, inertia: [1, 1, 1]}
