# Case 1's peak tip deflection and final pitch against the payload mass (a grid of 4 cases).
#   build/flexsim sweep examples/sweeps/payload_grid.yaml --out out/payload_grid --workers 2
scene: ../../scenes/case1.yaml
overrides: {simulation.t_end: 200}
grid:
  units[0].payload.mass: [100, 200, 400, 800]
metrics:
  peak_tip: max_abs(tip_defl_1)
  final_pitch: final(pitch_deg)
  beta_rms: "rms(beta_deg_1, after: 100)"   # quoted: YAML takes ": " for a mapping
  energy: max_abs(energy_residual)
