# expect-key: simulation.output_dt
# why: output_dt is at most t_end (here the default output_dt of 1 s with t_end 0.5 s).
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
simulation: {t_end: 0.5}
