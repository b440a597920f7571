# expect-key: simulation.t_end
# why: a list where a number is expected.
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
simulation: {t_end: [600]}
