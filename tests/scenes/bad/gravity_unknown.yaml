# expect-key: environment.gravity
# why: gravity is one of gradient, exact, none, uniform.
environment: {gravity: newton}
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
