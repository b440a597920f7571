# expect-key: platform.hub.inertia
# why: a free yaw (the spatial default) needs inertia about the platform's axis, and a line-mass platform has none.
model: spatial
environment: {type: free}
platform:
  mass: 1000
  length: 10
  EI: 1e6
  modes: 0
  hub: {mass: 100, inertia: [0, 50, 50]}
