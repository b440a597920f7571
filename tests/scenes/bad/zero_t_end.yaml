# expect-key: simulation.t_end
# why: the simulated time t_end is > 0.
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
simulation: {t_end: 0}
