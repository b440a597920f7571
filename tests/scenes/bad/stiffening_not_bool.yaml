# expect-key: units[0].slewing.stiffening
# why: stiffening is true or false, not a number or another word.
environment: {type: ground, gravity: none}
units:
  - slewing: {mass: 12, length: 10, EI: 14000, stiffening: yes please}
    modes: 1
