# expect-key: platform.EI
# why: a key without a value is a missing number, not a zero.
platform:
  mass: 120000
  length: 120
  EI:
  modes: 1
