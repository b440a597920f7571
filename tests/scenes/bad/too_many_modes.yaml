# expect-key: platform.modes
# why: more transverse modes than the generated catalogue holds (Model::build names the command).
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 99}
