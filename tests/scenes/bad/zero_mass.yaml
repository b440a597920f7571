# expect-key: units[0].slewing.mass
# why: a segment's mass must be > 0 (the model's check, reported with the scene's line).
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
units:
  - slewing: {mass: 0, length: 7.5, EI: 5.5e5}
