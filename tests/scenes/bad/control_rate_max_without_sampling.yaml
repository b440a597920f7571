# expect-key: control.coordinates.alpha_1.rate_max
# why: the slew-rate limit acts on the sampled loop: it needs control.sample_period.
environment: {type: ground}
units:
  - slewing: {mass: 20, length: 2, EI: 1e4}
    alpha: {initial_deg: 10, mode: actuated}
control:
  settling_time: 2
  coordinates:
    alpha_1: {desired_deg: 0, rate_max: 10}
