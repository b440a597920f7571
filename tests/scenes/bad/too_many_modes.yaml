# expect-key: platform.modes
# why: the generated kernels cover 0..4 transverse modes.
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 5}
