# expect-key: units[0].deployable.length
# why: the deployable segment's length must be > 0.
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    deployable: {mass: 200, length: -7.5, EI: 5.5e5}
    length: {initial: 7.5}
