# expect-key: (none)
# why: a scene is one YAML document; a second one after --- would be ignored silently.
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
---
units: []
