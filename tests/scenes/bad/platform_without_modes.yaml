# expect-key: platform.modes
# why: the platform states its number of transverse modes.
platform: {mass: 120000, length: 120, EI: 5.5e8}
