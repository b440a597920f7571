# expect-key: platform.pitch.initial
# why: an angle coordinate takes initial_deg; `initial` (a length's key) is refused with that hint.
platform:
  mass: 120000
  length: 120
  EI: 5.5e8
  modes: 1
  pitch: {initial: 0.5}
