# expect-key: base
# why: the base carries unit 1, so a scene without units has no base (its s would go unchecked).
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
base:
  s: {initial: 1000}
units: []
