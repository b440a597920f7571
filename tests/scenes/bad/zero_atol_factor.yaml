# expect-key: simulation.atol_factor
# why: atol_factor is > 0.
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
simulation: {atol_factor: 0}
