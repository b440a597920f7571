# expect-key: simulation.t_end
# why: 1e999 does not fit a double.
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
simulation: {t_end: 1e999}
