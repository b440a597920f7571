# expect-key: control.coordinates.length_1.desired
# why: a desired length obeys the length's range [max(L_s, L_d), L_s + L_d] = [7.5, 15] m, as a specified length does.
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    deployable: {mass: 200, length: 7.5, EI: 5.5e5}
    length: {initial: 10, mode: actuated}
control:
  settling_time: 20
  coordinates:
    length_1: {desired: 40}
