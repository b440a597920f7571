# expect-key: platform.length
# why: a map where a number is expected.
platform:
  mass: 120000
  length: {value: 120, unit: m}
  EI: 5.5e8
  modes: 1
