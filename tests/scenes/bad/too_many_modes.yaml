# expect-key: platform.modes
# why: a body larger than the runtime's buffers hold (kMaxBodyDofs), refused before any kernel is built on demand.
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 99}
