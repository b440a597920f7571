# expect-key: base.s.ramps[0]
# why: the ramp moves the base from 50 m to 70 m, off the 120 m platform.
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
base:
  s: {initial: 50, mode: ramps, ramps: [[0, 10, 20]]}
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}
