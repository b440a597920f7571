# A two-unit arm on the ground under uniform gravity: the first unit slews by sine ramps,
# the second is a fixed-length link on a rigid joint; everything else takes its default.
environment: {type: ground, gravity: uniform, g: 9.81}
units:
  - slewing: {mass: 20, length: 2, EI: 1e4}
    alpha:
      mode: ramps
      initial_deg: -90
      ramps:
        - [1, 4, 45]
        - [6, 4, -45]
  - joint: {mass: 2}
    slewing: {mass: 10, length: 1.5, EI: 5e3}
    modes: 2
    deflection: {initial: [0.01, 0.0]}
    modal_damping: [0.5, 0.5]
simulation: {t_end: 12, integrator: dopri5}
