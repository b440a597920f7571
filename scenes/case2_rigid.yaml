# Case 2, rigid manipulator: case2.yaml with every unit and joint rigid (modes 0, stiffness
# rigid); the platform stays flexible.  Compare x_e, y_e with case2.
name: case2_rigid
environment: {type: orbit, altitude: 400e3, gravity: gradient}
platform:
  mass: 120000
  length: 120
  EI: 5.5e8
  modes: 1
  pitch: {initial_deg: 0, mode: free}
  deflection: {initial: [1.0]}
base: {s: {initial: 55, mode: locked}}
units:
  - joint: {mass: 20, rotor_inertia: 10, stiffness: rigid}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    deployable: {mass: 200, length: 7.5, EI: 5.5e5}
    modes: 0
    alpha: {initial_deg: 90, mode: locked}
    length: {initial: 10, mode: locked}
  - joint: {mass: 20, rotor_inertia: 10, stiffness: rigid}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    deployable: {mass: 200, length: 7.5, EI: 5.5e5}
    modes: 0
    alpha: {initial_deg: -30, mode: locked}
    length: {initial: 10, mode: locked}
  - joint: {mass: 20, rotor_inertia: 10, stiffness: rigid}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    deployable: {mass: 200, length: 7.5, EI: 5.5e5}
    modes: 0
    alpha: {initial_deg: 30, mode: locked}
    length: {initial: 10, mode: locked}
  - joint: {mass: 20, rotor_inertia: 10, stiffness: rigid}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    deployable: {mass: 200, length: 7.5, EI: 5.5e5}
    modes: 0
    alpha: {initial_deg: -30, mode: locked}
    length: {initial: 10, mode: locked}
  - joint: {mass: 20, rotor_inertia: 10, stiffness: rigid}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    deployable: {mass: 200, length: 7.5, EI: 5.5e5}
    modes: 0
    alpha: {initial_deg: 30, mode: locked}
    length: {initial: 10, mode: locked}
simulation: {t_end: 120, output_dt: 0.1, integrator: bdf, rtol: 1e-12}
