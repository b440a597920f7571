# expect-key: platform
# why: an orbit scene (the default environment) needs a platform.
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}
