# expect-key: units[0].alpha.force
# why: an actuated angle takes a torque, not a force.
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    alpha: {mode: actuated, force: 3}
