# expect-key: units[0].modal_damping
# why: modal damping coefficients are >= 0, on a unit as on the platform (Model::build checks both).
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1, modal_damping: [0]}
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    modes: 1
    modal_damping: [-50]
