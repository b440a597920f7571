# expect-key: (none)
# why: a `,` after the top-level map is a syntax error (yaml-cpp 0.7 alone would ignore it, or loop for ever on it).
{platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}, units: []},
