# expect-key: units[0].slewing.masss
# why: `masss` is an unknown key; the closest known one, `mass`, is suggested.
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
units:
  - slewing: {masss: 200, length: 7.5, EI: 5.5e5}
