# expect-key: control.noise.seed
# why: measurement noise is reproducible from its seed, which must be given.
environment: {type: ground}
units:
  - slewing: {mass: 20, length: 2, EI: 1e4}
    alpha: {initial_deg: 10, mode: actuated}
control:
  settling_time: 2
  sample_period: 0.01
  noise: {angle_deg: 0.1}
  coordinates:
    alpha_1: {desired_deg: 0}
