name: faults_pour_noise
doc: >
  pour_noise (scenarios/faults/) moved about: each object by up to 2 cm and 5 degrees, another
  seed (other noise samples), and the fault at another moment (a slip, a tough crust or a
  locked arm at the 1st to 8th start of its node; a displacement 0.5 to 1.5 times as late).
  The recovery rate per fault kind (benchmarks/faults.py, docs/faults.md).
scenario: pour_noise
cases: 20
seed: 7
vary:
  objects.cup1.at: {uniform: [[-0.87, 0.63], [-0.83, 0.67]]}
  objects.cup1.yaw_deg: {uniform: [-5.0, 5.0]}
  objects.cup2.at: {uniform: [[-0.97, 0.93], [-0.93, 0.97]]}
  objects.cup2.yaw_deg: {uniform: [-5.0, 5.0]}
  seed: {integers: [0, 1000]}
