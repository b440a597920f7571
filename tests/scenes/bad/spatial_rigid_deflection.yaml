# expect-key: units[0].deflection_w.initial
# why: a unit with no modes of w (modes_w: 0, the default with modes: 0) has no initial w deflection to give.
model: spatial
environment: {type: ground, gravity: none}
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    deflection_w: {initial: [0.1]}
