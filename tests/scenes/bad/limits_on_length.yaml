# expect-key: units[0].length.limits_deg
# why: only an angle takes limits_deg; a length's range is its segments' [max(L_s, L_d), L_s + L_d].
environment: {type: ground, gravity: none}
units:
  - slewing: {mass: 20, length: 2, EI: 1e4}
    deployable: {mass: 20, length: 2, EI: 1e4}
    length: {initial: 3, mode: locked, limits_deg: [0, 1]}
