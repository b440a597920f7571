# expect-key: units[0].length.initial
# why: a unit cannot be shorter than its longer segment (here the 9 m deployable one).
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    deployable: {mass: 200, length: 9, EI: 5.5e5}
    length: {initial: 8}
