# expect-key: units[0].deflection.initial[1]
# why: every entry of a modal list is a number.
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    modes: 2
    deflection: {initial: [0.1, small]}
