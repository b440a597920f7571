# expect-key: platform.length
# why: the platform's length must be > 0.
platform: {mass: 120000, length: -120, EI: 5.5e8, modes: 1}
