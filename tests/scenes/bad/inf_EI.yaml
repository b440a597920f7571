# expect-key: platform.EI
# why: .inf is not a finite number.
platform: {mass: 120000, length: 120, EI: .inf, modes: 1}
