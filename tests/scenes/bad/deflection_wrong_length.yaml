# expect-key: platform.deflection.initial
# why: one initial deflection per platform mode: two values for one mode is a list of the wrong length.
platform:
  mass: 120000
  length: 120
  EI: 5.5e8
  modes: 1
  deflection: {initial: [1.0, 0.5]}
