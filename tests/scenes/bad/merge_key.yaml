# expect-key: units[1].<<
# why: YAML merge keys are not part of the format (yaml-cpp reads `<<` as a plain key).
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
units:
  - &link
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
  - <<: *link
    modes: 1
