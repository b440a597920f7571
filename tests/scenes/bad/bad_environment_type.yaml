# expect-key: environment.type
# why: the environment is orbit or ground.
environment: {type: moon}
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
