# expect-key: environment.gravity
# why: a free scene has no gravity: gradient (an orbit's field) would be read as none, so it is refused.
model: spatial
environment: {type: free, gravity: gradient}
platform: {mass: 1000, length: 10, EI: 1e6, modes: 0, yaw: {mode: locked}}
