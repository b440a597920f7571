# expect-key: simulaton
# why: a misspelt top-level key is refused (with `simulation` suggested), not ignored.
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
simulaton: {t_end: 10}
