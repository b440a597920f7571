# expect-key: base.s.initial
# why: the base lies on the platform, |s| <= L_p/2 = 60 m.
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
base:
  s: {initial: 61}
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}
