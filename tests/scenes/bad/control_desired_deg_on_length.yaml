# expect-key: control.coordinates.length_1.desired_deg
# why: a length's desired value is `desired`, in metres.
platform: {mass: 120000, length: 120, EI: 5.5e8, modes: 1}
units:
  - slewing: {mass: 200, length: 7.5, EI: 5.5e5}
    deployable: {mass: 200, length: 7.5, EI: 5.5e5}
    length: {initial: 10, mode: actuated}
control:
  settling_time: 20
  coordinates:
    length_1: {desired_deg: 12}
