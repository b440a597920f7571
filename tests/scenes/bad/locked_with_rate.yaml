# expect-key: units[0].alpha.rate_deg
# why: a locked coordinate starts at rest (the model's check, under the file's key rate_deg).
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    alpha: {mode: locked, initial_deg: 50, rate_deg: 2}
