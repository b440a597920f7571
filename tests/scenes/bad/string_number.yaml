# expect-key: platform.mass
# why: a quoted "120000" is a string, not a number.
platform: {mass: "120000", length: 120, EI: 5.5e8, modes: 1}
