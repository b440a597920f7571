# expect-key: platform
# why: a ground scene has no platform: its first joint is fixed at the origin.
environment: {type: ground}
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}
