# Issue 25's spatial rigid chain ("Speed", the peers bench's chain): N = 10
# slender rods (7.5 m, 200 kg, line masses: no inertia about their own axis), revolute joints
# alternating about z (odd k) and y (even k) of the parent's tip frame, joint 1 at the origin, no
# gravity; the state q_k = 0.1 sin k rad, q'_k = 0.2 cos k rad/s and the torques 10 sin 2k N m
# (k = 1..10), the angles in degrees here (shortest round-trip decimals).  scene_test checks these numbers against the formulas.
name: peers_chain_10
model: spatial
environment: {type: ground, gravity: none}
units:
  - joint: {axis: z}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    alpha: {mode: actuated, initial_deg: 4.821273601220949, rate_deg: 6.19140835748618, torque: 9.092974268256818}
  - joint: {axis: y}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    alpha: {mode: actuated, initial_deg: 5.209890487921737, rate_deg: -4.768691478374356, torque: -7.5680249530792825}
  - joint: {axis: z}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    alpha: {mode: actuated, initial_deg: 0.8085580866682552, rate_deg: -11.344478360965004, torque: -2.7941549819892586}
  - joint: {axis: y}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    alpha: {mode: actuated, initial_deg: -4.336158890611358, rate_deg: -7.490204156226857, torque: 9.893582466233818}
  - joint: {axis: z}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    alpha: {mode: actuated, initial_deg: -5.494231381084158, rate_deg: 3.250529206900015, torque: -5.440211108893697}
  - joint: {axis: y}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    alpha: {mode: actuated, initial_deg: -1.6009328777343708, rate_deg: 11.002741007786485, torque: -5.365729180004349}
  - joint: {axis: z}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    alpha: {mode: actuated, initial_deg: 3.7642559303241634, rate_deg: 8.639083467853938, torque: 9.906073556948703}
  - joint: {axis: y}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    alpha: {mode: actuated, initial_deg: 5.6686051957983015, rate_deg: -1.6673075712488692, torque: -2.879033166650653}
  - joint: {axis: z}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    alpha: {mode: actuated, initial_deg: 2.3612649863677158, rate_deg: -10.440783718528282, torque: -7.509872467716761}
  - joint: {axis: y}
    slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    alpha: {mode: actuated, initial_deg: -3.117011361997944, rate_deg: -9.615051465133853, torque: 9.129452507276277}
simulation: {t_end: 10, output_dt: 0.05, integrator: bdf, rtol: 1e-10}
