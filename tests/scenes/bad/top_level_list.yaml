# expect-key: (none)
# why: the top level of a scene is a map of keys, not a list.
- platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
