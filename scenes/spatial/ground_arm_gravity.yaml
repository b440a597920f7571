# A two-unit rigid arm on the ground under uniform gravity (along -Y): joint 1 about z slews by
# sine ramps in the vertical X-Y plane, joint 2 turns about y of unit 1's tip frame (out of that
# plane) on a flexible joint (spring and damper on beta), with a payload of three inertias.
name: ground_arm_gravity
model: spatial
environment: {type: ground, gravity: uniform, g: 9.81}
units:
  - joint: {axis: z, mass: 5, rotor_inertia: 2}
    slewing: {mass: 20, length: 2, EI: 1e4}
    alpha:
      mode: ramps
      initial_deg: -90
      ramps:
        - [1, 4, 45]
        - [6, 4, -45]
  - joint: {axis: y, mass: 2, rotor_inertia: 0.5, stiffness: 2e3, damping: 5}
    slewing: {mass: 10, length: 1.5, EI: 5e3}
    payload: {mass: 4, inertia: [0.02, 0.05, 0.05]}
    alpha: {initial_deg: 30, mode: free}
    beta: {initial_deg: 2}
simulation: {t_end: 12, integrator: dopri5}
