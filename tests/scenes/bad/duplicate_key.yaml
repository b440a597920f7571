# expect-key: platform.mass
# why: a key given twice in one map is refused (yaml-cpp would keep one of them quietly).
platform:
  mass: 120000
  length: 120
  EI: 5.5e8
  mass: 12000
  modes: 1
