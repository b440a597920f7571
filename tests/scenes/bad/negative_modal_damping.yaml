# expect-key: platform.modal_damping
# why: modal damping coefficients are >= 0.
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1, modal_damping: [-0.1]}
