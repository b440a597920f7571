# expect-key: environment.g
# why: g is the strength of uniform gravity and is given only with gravity uniform.
environment: {type: ground, g: 9.81}
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}
