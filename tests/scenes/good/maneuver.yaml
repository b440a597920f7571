# Every kind of coordinate in one orbit scene: an actuated pitch, a ramped base translation,
# a free slew on a damped flexible joint and a deployment by ramps, with longitudinal modes.
name: maneuver-1
environment:
  type: orbit
  altitude: 500e3
  true_anomaly_deg: 10
platform:
  mass: 120000
  length: 120
  EI: 5.5e8
  EA: 1e10
  modes: 2
  longitudinal_modes: 1
  pitch: {mode: actuated, initial_deg: -90, rate_deg: 0.01, torque: 5}
  longitudinal: {initial: [0.001]}
  modal_damping: [0.0, 0.1]
base:
  mass: 50
  s:
    mode: ramps
    initial: -30
    ramps: [[10, 20, 40], [40, 10, -5.5]]
units:
  - joint: {mass: 20, rotor_inertia: 10, stiffness: 1e4, damping: 2}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5, EA: 1e8}
    deployable: {mass: 200, length: 7.5, EI: 5.5e5, EA: 1e8}
    modes: 1
    longitudinal_modes: 1
    payload: {mass: 400, inertia: 3}
    alpha: {mode: free, initial_deg: 90, rate_deg: 1}
    length:
      initial: 7.5
      mode: ramps
      ramps: [[0, 30, 7.5]]
    beta: {initial_deg: 1, rate_deg: 0}
simulation:
  t_end: 100
  output_dt: 0.25
  integrator: rk8
  rtol: 1e-9
  atol_factor: 10
  max_step: 0.5
