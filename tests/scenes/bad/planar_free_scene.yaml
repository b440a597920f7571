# expect-key: environment.type
# why: the planar model has no free scene (its platform origin orbits); free scenes need model: spatial.
environment: {type: free}
platform: {mass: 1000, length: 10, EI: 1e6, modes: 0}
