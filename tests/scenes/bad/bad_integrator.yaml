# expect-key: simulation.integrator
# why: the integrator is one of bdf, bdf-spgmr, adams, dopri5, rk8.
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
simulation: {integrator: euler}
