# A ground-fixed cantilever: the paper's 7.5 m, 200 kg, EI 5.5e5 link, clamped at the origin
# (alpha locked), one mode.  `flexsim modes` gives lambda_1^2 sqrt(EI/(rho L^4)) = 8.977 rad/s.
name: cantilever
environment: {type: ground, gravity: none}
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    modes: 1
    alpha: {initial_deg: 0, mode: locked}
    deflection: {initial: [0.05]}
simulation: {t_end: 10, output_dt: 0.01, integrator: bdf, rtol: 1e-10}
