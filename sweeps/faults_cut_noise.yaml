name: faults_cut_noise
doc: >
  cut_noise (scenarios/faults/) moved about: each object by up to 2 cm and 5 degrees, another
  seed (other noise samples), and the fault at another moment (a slip, a tough crust or a
  locked arm at the 1st to 8th start of its node; a displacement 0.5 to 1.5 times as late).
  The recovery rate per fault kind (benchmarks/faults.py, docs/faults.md).
scenario: cut_noise
cases: 20
seed: 7
vary:
  objects.bread.at: {uniform: [[-0.97, 0.83], [-0.93, 0.87]]}
  objects.bread.yaw_deg: {uniform: [85.0, 95.0]}
  objects.knife.at: {uniform: [[-0.87, 1.23], [-0.83, 1.27]]}
  objects.knife.yaw_deg: {uniform: [-95.0, -85.0]}
  seed: {integers: [0, 1000]}
