# expect-key: name
# why: the name becomes the output folder, so it is a plain file name (no `/` or `..`).
name: ../../etc
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
