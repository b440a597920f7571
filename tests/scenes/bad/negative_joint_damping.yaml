# expect-key: units[0].joint.damping
# why: a joint damper's coefficient is >= 0.
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
units:
  - joint: {stiffness: 1e4, damping: -1}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
