# expect-key: control
# why: the feedback-linearization controller is built on the planar model only so far.
model: spatial
environment: {type: ground, gravity: none}
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    alpha: {mode: actuated}
control:
  settling_time: 10
  coordinates:
    alpha_1: {desired_deg: 10}
