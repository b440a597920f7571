# expect-key: control.delay
# why: the sampled loop delays by whole samples: 0.015 s is not a multiple of 0.01 s.
environment: {type: ground}
units:
  - slewing: {mass: 20, length: 2, EI: 1e4}
    alpha: {initial_deg: 10, mode: actuated}
control:
  settling_time: 2
  sample_period: 0.01
  delay: 0.015
  coordinates:
    alpha_1: {desired_deg: 0}
