# expect-key: environment.altitude_in_km
# why: an unknown key with no close match lists the keys of its level.
environment: {altitude_in_km: 400}
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
