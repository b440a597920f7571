# Robustness of Fig. 8's controlled maneuver (docs/control.md "Robustness studies"): the plant is
# scenes/fig8.yaml with a 100 kg payload; the controller's own model keeps the nominal 100 kg
# (control.model) while the plant's payload and link stiffness are dispersed, and the loop is
# sampled (0.5 ms), delayed and noisy (sample i's noise seed 1 + i).  Run by examples/robustness.py
# (the CSV, plots and the delay margin), or alone:
#   build/flexsim sweep examples/sweeps/fig8_robustness.yaml --out out/fig8_robust --workers 2
scene: ../../scenes/fig8.yaml
overrides:
  simulation.t_end: 40                  # s: the maneuver settles in 22.22 s; growth: 30-40 s over 20-30 s
  simulation.output_dt: 0.05
  units[0].payload.mass: 100            # kg: the plant's nominal payload (the scene has none)
  control.model: {"units[0].payload.mass": 100}   # what the controller believes, whatever the plant
  control.sample_period: 0.0005         # s: zero-order hold
grid:
  control.delay: [0, 0.0005, 0.001]     # s: whole samples; the continuous loop's margin is 0.92 ms
monte_carlo:
  samples: 8
  seed: 27
  vary:
    units[0].payload.mass: {uniform: [50, 150]}          # kg: the plant's, the model keeps 100
    units[0].slewing.EI: {lognormal: [13.2177, 0.2]}      # N m^2, median 5.5e5 (the scene's)
    units[0].deployable.EI: {lognormal: [13.2177, 0.2]}
    control.noise.angle_deg: {uniform: [0, 0.01]}        # deg: the measurement's standard deviation
    control.noise.rate_deg: {uniform: [0, 0.05]}         # deg/s
    control.noise.seed: {index: 1}                       # sample i's seed 1 + i, alike at every delay
metrics:
  settling_alpha: settling_time(err_alpha_deg_1, 0.02)   # s: |slew error| within 2 % of its 10 deg
  settling_length: settling_time(err_length_1, 0.02)     # s: |deployment error| within 2 % of 2 m
  peak_tip: max_abs(tip_defl_1)                          # m
  peak_u_alpha: max_abs(u_alpha_1)                       # N m: the slew torque
  peak_u_length: max_abs(u_length_1)                     # N: the deployment force
  growth: growth(u_alpha_1, 10)                          # the slew torque's last 10 s over the 10 s before
  stable: stable(u_alpha_1, 10, 2)                       # 1: it has not grown more than twofold
