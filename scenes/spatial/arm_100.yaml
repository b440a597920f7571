# The viewer's 100-unit spatial benchmark (issue 26, tests/viewer3d_test.py prints its frame rate):
# 100 rigid rods of 1 m and 2 kg on the ground, no gravity, joints alternating about z (odd k) and
# y (even k) of the parent's tip frame, every joint free, at rest but for joint k's rate
# 2 sin k deg/s; a short run (2 s) for the page's 100 x 16 points a frame.
name: arm_100_spatial
model: spatial
environment: {type: ground, gravity: none}
units:
  - joint: {axis: z}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 0.887, rate_deg: 1.683}
  - joint: {axis: y}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 1.694, rate_deg: 1.819}
  - joint: {axis: z}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 2.350, rate_deg: 0.282}
  - joint: {axis: y}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 2.796, rate_deg: -1.514}
  - joint: {axis: z}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 2.992, rate_deg: -1.918}
  - joint: {axis: y}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 2.922, rate_deg: -0.559}
  - joint: {axis: z}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 2.590, rate_deg: 1.314}
  - joint: {axis: y}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 2.026, rate_deg: 1.979}
  - joint: {axis: z}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 1.282, rate_deg: 0.824}
  - joint: {axis: y}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 0.423, rate_deg: -1.088}
  - joint: {axis: z}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: -0.473, rate_deg: -2.000}
  - joint: {axis: y}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: -1.328, rate_deg: -1.073}
  - joint: {axis: z}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: -2.063, rate_deg: 0.840}
  - joint: {axis: y}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: -2.615, rate_deg: 1.981}
  - joint: {axis: z}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: -2.933, rate_deg: 1.301}
  - joint: {axis: y}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: -2.988, rate_deg: -0.576}
  - joint: {axis: z}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: -2.777, rate_deg: -1.923}
  - joint: {axis: y}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: -2.318, rate_deg: -1.502}
  - joint: {axis: z}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: -1.652, rate_deg: 0.300}
  - joint: {axis: y}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: -0.838, rate_deg: 1.826}
  - joint: {axis: z}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 0.050, rate_deg: 1.673}
  - joint: {axis: y}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 0.935, rate_deg: -0.018}
  - joint: {axis: z}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 1.735, rate_deg: -1.692}
  - joint: {axis: y}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 2.381, rate_deg: -1.811}
  - joint: {axis: z}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 2.814, rate_deg: -0.265}
  - joint: {axis: y}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 2.996, rate_deg: 1.525}
  - joint: {axis: z}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 2.910, rate_deg: 1.913}
  - joint: {axis: y}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 2.564, rate_deg: 0.542}
  - joint: {axis: z}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 1.989, rate_deg: -1.327}
  - joint: {axis: y}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 1.236, rate_deg: -1.976}
  - joint: {axis: z}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 0.373, rate_deg: -0.808}
  - joint: {axis: y}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: -0.523, rate_deg: 1.103}
  - joint: {axis: z}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: -1.373, rate_deg: 2.000}
  - joint: {axis: y}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: -2.100, rate_deg: 1.058}
  - joint: {axis: z}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: -2.639, rate_deg: -0.856}
  - joint: {axis: y}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: -2.943, rate_deg: -1.984}
  - joint: {axis: z}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: -2.984, rate_deg: -1.287}
  - joint: {axis: y}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: -2.758, rate_deg: 0.593}
  - joint: {axis: z}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: -2.286, rate_deg: 1.928}
  - joint: {axis: y}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: -1.610, rate_deg: 1.490}
  - joint: {axis: z}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: -0.790, rate_deg: -0.317}
  - joint: {axis: y}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 0.101, rate_deg: -1.833}
  - joint: {axis: z}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 0.982, rate_deg: -1.664}
  - joint: {axis: y}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 1.776, rate_deg: 0.035}
  - joint: {axis: z}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 2.411, rate_deg: 1.702}
  - joint: {axis: y}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 2.831, rate_deg: 1.804}
  - joint: {axis: z}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 2.998, rate_deg: 0.247}
  - joint: {axis: y}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 2.897, rate_deg: -1.537}
  - joint: {axis: z}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 2.537, rate_deg: -1.908}
  - joint: {axis: y}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 1.951, rate_deg: -0.525}
  - joint: {axis: z}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 1.190, rate_deg: 1.340}
  - joint: {axis: y}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 0.323, rate_deg: 1.973}
  - joint: {axis: z}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: -0.573, rate_deg: 0.792}
  - joint: {axis: y}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: -1.417, rate_deg: -1.118}
  - joint: {axis: z}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: -2.135, rate_deg: -2.000}
  - joint: {axis: y}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: -2.663, rate_deg: -1.043}
  - joint: {axis: z}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: -2.952, rate_deg: 0.872}
  - joint: {axis: y}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: -2.978, rate_deg: 1.986}
  - joint: {axis: z}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: -2.738, rate_deg: 1.273}
  - joint: {axis: y}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: -2.253, rate_deg: -0.610}
  - joint: {axis: z}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: -1.567, rate_deg: -1.932}
  - joint: {axis: y}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: -0.741, rate_deg: -1.478}
  - joint: {axis: z}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 0.151, rate_deg: 0.335}
  - joint: {axis: y}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 1.030, rate_deg: 1.840}
  - joint: {axis: z}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 1.817, rate_deg: 1.654}
  - joint: {axis: y}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 2.441, rate_deg: -0.053}
  - joint: {axis: z}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 2.847, rate_deg: -1.711}
  - joint: {axis: y}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 2.999, rate_deg: -1.796}
  - joint: {axis: z}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 2.883, rate_deg: -0.230}
  - joint: {axis: y}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 2.510, rate_deg: 1.548}
  - joint: {axis: z}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 1.912, rate_deg: 1.902}
  - joint: {axis: y}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 1.144, rate_deg: 0.508}
  - joint: {axis: z}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 0.273, rate_deg: -1.354}
  - joint: {axis: y}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: -0.622, rate_deg: -1.970}
  - joint: {axis: z}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: -1.462, rate_deg: -0.776}
  - joint: {axis: y}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: -2.170, rate_deg: 1.132}
  - joint: {axis: z}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: -2.686, rate_deg: 1.999}
  - joint: {axis: y}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: -2.961, rate_deg: 1.028}
  - joint: {axis: z}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: -2.971, rate_deg: -0.888}
  - joint: {axis: y}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: -2.717, rate_deg: -1.988}
  - joint: {axis: z}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: -2.219, rate_deg: -1.260}
  - joint: {axis: y}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: -1.524, rate_deg: 0.626}
  - joint: {axis: z}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: -0.692, rate_deg: 1.937}
  - joint: {axis: y}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 0.202, rate_deg: 1.466}
  - joint: {axis: z}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 1.077, rate_deg: -0.352}
  - joint: {axis: y}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 1.857, rate_deg: -1.847}
  - joint: {axis: z}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 2.470, rate_deg: -1.644}
  - joint: {axis: y}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 2.863, rate_deg: 0.071}
  - joint: {axis: z}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 3.000, rate_deg: 1.720}
  - joint: {axis: y}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 2.869, rate_deg: 1.788}
  - joint: {axis: z}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 2.482, rate_deg: 0.212}
  - joint: {axis: y}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 1.873, rate_deg: -1.559}
  - joint: {axis: z}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 1.097, rate_deg: -1.897}
  - joint: {axis: y}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: 0.223, rate_deg: -0.491}
  - joint: {axis: z}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: -0.671, rate_deg: 1.367}
  - joint: {axis: y}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: -1.505, rate_deg: 1.967}
  - joint: {axis: z}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: -2.205, rate_deg: 0.759}
  - joint: {axis: y}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: -2.708, rate_deg: -1.147}
  - joint: {axis: z}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: -2.968, rate_deg: -1.998}
  - joint: {axis: y}
    slewing: {mass: 2, length: 1, EI: 1e4}
    alpha: {mode: free, initial_deg: -2.964, rate_deg: -1.013}
simulation: {t_end: 2, output_dt: 0.02, integrator: dopri5, rtol: 1e-6}
