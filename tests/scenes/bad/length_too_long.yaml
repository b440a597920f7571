# expect-key: units[0].length.initial
# why: a unit's length lies in [max(L_s, L_d), L_s + L_d] = [7.5, 15].
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    deployable: {mass: 200, length: 7.5, EI: 5.5e5}
    length: {initial: 16}
