# expect-key: simulation.max_step
# why: max_step is >= 0 (0: no limit).
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
simulation: {max_step: -1}
