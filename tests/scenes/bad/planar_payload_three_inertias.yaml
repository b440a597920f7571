# expect-key: units[0].payload.inertia
# why: a planar payload turns about z only; three inertias need model: spatial.
environment: {type: ground, gravity: none}
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    payload: {mass: 10, inertia: [1, 2, 3]}
