# expect-key: base
# why: the mobile base rides on the platform, so a ground scene has none.
environment: {type: ground}
base: {mass: 10}
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}
