# expect-key: environment.gravity
# why: exact (quadrature) gravity is a known word that the model does not offer (docs/scenes.md: not needed).
environment: {type: orbit, gravity: exact}
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
