name: cut_noise
doc: >
  bread_island with a noisy detector (2 mm, 1 degree on every pose it reports): the slices
  come out within a few millimetres of 20 mm, and a grasp that misses is tried again.
kitchen: kitchen
robot: {base: {xy: [-0.3, 0.9], yaw_deg: 180}, torso: 0.2}
objects:
  bread: {type: bread, on: island, at: [-0.95, 0.85], yaw_deg: 90}
  knife: {type: big_knife, on: island, at: [-0.85, 1.25], yaw_deg: -90}
task: {tree: cut, with: {object: bread, arm: right}}
faults:
  - {kind: noise, sigma_m: 0.002, sigma_deg: 1.0}
expect:
  status: success
  slices: {min: 6}
  thickness_mm: {min: 14, max: 26}
seed: 3
