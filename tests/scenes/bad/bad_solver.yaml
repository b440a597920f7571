# expect-key: simulation.solver
# why: the solver is one of auto, articulated, multipliers.
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
simulation: {solver: featherstone}
