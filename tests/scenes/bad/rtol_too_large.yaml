# expect-key: simulation.rtol
# why: rtol lies in (0, 0.1].
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
simulation:
  t_end: 10
  rtol: 0.5
