# expect-key: environment.type
# why: the spatial model has ground and free scenes only so far: an orbit (the default environment) is refused at load.
model: spatial
environment: {type: orbit}
platform: {mass: 1000, length: 10, EI: 1e6, modes: 0, yaw: {mode: locked}}
