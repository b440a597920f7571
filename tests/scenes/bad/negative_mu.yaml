# expect-key: environment.mu
# why: the gravitational parameter mu is > 0.
environment: {mu: -3.986e14}
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
