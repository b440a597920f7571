# expect-key: units[0].joint.stiffness
# why: a finite joint stiffness must be > 0 (an infinitely stiff joint is written `rigid`).
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
units:
  - joint: {stiffness: 0}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
