# expect-key: environment.altitude
# why: an altitude below minus the Earth's radius puts the orbit inside the Earth's centre.
environment: {altitude: -7000e3}
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
