# expect-key: units[0].payload.inertia
# why: a payload's inertia may be 0 but not negative.
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    payload: {mass: 400, inertia: -1}
