# expect-key: units[0].slewing.stiffening
# why: a member without transverse modes does not bend, so it has nothing to shorten.
environment: {type: ground, gravity: none}
units:
  - slewing: {mass: 12, length: 10, EI: 14000, stiffening: true}
    modes: 0
