# expect-key: platform.pitch.initial_deg
# why: the pitch starts at 10 deg, outside its limits_deg [-5, 5].
platform: {mass: 1000, length: 10, EI: 1e6, modes: 0, pitch: {initial_deg: 10, mode: free, limits_deg: [-5, 5]}}
