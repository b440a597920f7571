# expect-key: environment
# why: the environment is a map of keys, not a word.
environment: orbit
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
