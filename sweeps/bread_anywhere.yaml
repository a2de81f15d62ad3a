name: bread_anywhere
doc: The loaf and its knife anywhere on the island, turned any way (the example of docs/sweeps.md).
scenario: bread_island
cases: 20
seed: 7
vary:
  objects.bread.at: {uniform: [[-1.50, 0.0], [-0.75, 1.8]]}
  objects.bread.yaw_deg: {uniform: [0, 360]}
  objects.knife.at: {uniform: [[-1.50, 0.0], [-0.75, 1.8]]}
  objects.knife.yaw_deg: {choice: [0, 90, 180, 270]}
  seed: {integers: [0, 1000]}
  faults: {choice: [[], [{kind: slip, object: knife, at: {node: slice_down, start: 3}}]]}
expect: {success_rate: {min: 0.95}}
