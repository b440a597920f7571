# expect-key: units[0].beta.initial
# why: beta is an angle: its initial value is initial_deg.
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
units:
  - joint: {stiffness: 1e4}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    beta: {initial: 0.1}
