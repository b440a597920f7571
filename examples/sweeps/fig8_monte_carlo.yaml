# Monte Carlo of the paper's Fig. 8 maneuver (10 deg slew and 2 m deployment under feedback-
# linearization control, the platform held at the local horizontal): payload mass, joint
# stiffness and initial pitch dispersed; the settling time of the slew and the peak tip
# deflection per sample (docs/sweeps.md).
#   build/flexsim sweep examples/sweeps/fig8_monte_carlo.yaml --out out/fig8_mc --workers 2
scene: ../../scenes/fig8.yaml
monte_carlo:
  samples: 500
  seed: 1
  vary:
    units[0].payload.mass: {uniform: [50, 400]}            # kg (the scene has none)
    units[0].joint.stiffness: {lognormal: [9.2103, 0.3]}  # N m/rad, median 1e4 (the scene's)
    platform.pitch.initial_deg: {normal: [-89, 0.3]}      # deg, the scene's 1 deg disturbance
metrics:
  settling_alpha: settling_time(err_alpha_deg_1, 0.02)    # s, |error| within 2 % of its peak
  settling_length: settling_time(err_length_1, 0.02)
  peak_tip: max_abs(tip_defl_1)                           # m
  peak_beta: max_abs(beta_deg_1)                          # deg, the joint's deflection
  final_pitch_err: final(err_pitch_deg)
  energy_residual: max_abs(energy_residual)
