# expect-key: environment.gravity
# why: uniform gravity belongs to ground scenes.
environment: {type: orbit, gravity: uniform}
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
