name: faults_cut_knocked_away
doc: >
  cut_knocked_away (scenarios/faults/) moved about: each object by up to 2 cm and 5 degrees,
  another seed, the slip at the 1st to 8th slice, and the knife knocked 0.7 to 1.0 m along the
  island as the robot reaches for it. The recovery rate per fault kind (benchmarks/faults.py,
  docs/faults.md).
scenario: cut_knocked_away
cases: 20
seed: 7
vary:
  objects.bread.at: {uniform: [[-0.97, 0.83], [-0.93, 0.87]]}
  objects.bread.yaw_deg: {uniform: [85.0, 95.0]}
  objects.knife.at: {uniform: [[-0.87, 1.23], [-0.83, 1.27]]}
  objects.knife.yaw_deg: {uniform: [-95.0, -85.0]}
  seed: {integers: [0, 1000]}
  faults.0.at.start: {integers: [1, 8]}
  faults.0.at.after_s: {uniform: [0.15, 0.45]}
  faults.1.offset: {uniform: [[0.0, 0.7, 0.0], [0.0, 1.0, 0.0]]}
