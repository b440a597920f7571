# expect-key: units[0].alpha.limits_deg
# why: limits are two numbers, [lo, hi].
environment: {type: ground, gravity: none}
units:
  - slewing: {mass: 20, length: 2, EI: 1e4}
    alpha: {mode: free, limits_deg: [-45, 0, 45]}
