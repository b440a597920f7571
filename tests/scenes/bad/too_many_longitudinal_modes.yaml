# expect-key: units[0].longitudinal_modes
# why: more longitudinal modes than the runtime's buffers hold (kMaxBodyDofs), refused before any kernel is built on demand.
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5, EA: 1e8}
    longitudinal_modes: 8
