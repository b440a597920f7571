# expect-key: units[0].joint.damping
# why: a joint damper needs a finite stiffness.
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
units:
  - joint: {mass: 20, stiffness: rigid, damping: 0}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
