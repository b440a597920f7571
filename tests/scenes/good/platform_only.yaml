# A bare rigid platform in orbit: no units, defaults everywhere else.
platform: {mass: 1000, length: 10, EI: 1e6, modes: 0}
units: []
