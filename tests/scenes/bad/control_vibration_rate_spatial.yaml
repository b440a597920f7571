# expect-key: control.vibration
# why: rate feedback, as the LQR, is the planar model's so far (docs/control.md, "Rate feedback").
model: spatial
environment: {type: free}
platform:
  mass: 2000                                   # kg
  length: 10                                   # m
  EI: 5.5e8
  modes: 0
  pitch: {initial_deg: 3, mode: actuated}      # inertial in a free scene
  roll: {initial_deg: -2, mode: actuated}
  yaw: {initial_deg: 2, mode: actuated}
  hub: {mass: 500, inertia: [800, 600, 600]}   # kg, kg m^2 (J_x, J_y, J_z)
base:
  s: {initial: 5, mode: locked}                # unit 1 at the platform's +x end
units:
  - joint: {axis: y, mass: 20, rotor_inertia: 10}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    modes: 1
    alpha: {initial_deg: 0, mode: actuated}
  - joint: {axis: x, mass: 10, rotor_inertia: 5}
    slewing: {mass: 100, length: 5, EI: 2e5}
    modes: 1
    alpha: {initial_deg: 0, mode: actuated}
  - joint: {axis: z, mass: 5}
    slewing: {mass: 40, length: 3, EI: 1e5}
    payload: {mass: 30, inertia: [2, 1, 1]}
    alpha: {initial_deg: 10, mode: actuated}
control:
  vibration: {type: rate_feedback, gain: 1}
  settling_time: 4
  coordinates:
    pitch: {desired_deg: 0}
    roll: {desired_deg: 0}
    yaw: {desired_deg: 0}
    alpha_1: {desired_deg: 0, ramps: [[2, 20, 40]]}
    alpha_2: {desired_deg: 0, ramps: [[5, 20, 30]]}
    alpha_3: {desired_deg: 10, ramps: [[10, 20, -45]]}
simulation: {t_end: 40, output_dt: 0.1, integrator: bdf, rtol: 1e-8}
