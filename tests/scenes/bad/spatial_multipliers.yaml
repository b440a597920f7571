# expect-key: simulation.solver
# why: the paper's multipliers are a solver of the planar model; the spatial model runs the articulated recursion.
model: spatial
environment: {type: ground, gravity: none}
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}
simulation: {solver: multipliers}
