# expect-key: units[0].joint.stiffness
# why: the stiffness is a number or the word `rigid`; `stiff` is neither.
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
units:
  - joint: {stiffness: stiff}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
