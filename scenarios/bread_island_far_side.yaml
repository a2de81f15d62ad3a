name: bread_island_far_side
doc: >
  The loaf and its knife near the island's far side, out of reach across the island's 0.9 m:
  the robot drives around the island to the far side and cuts there.
kitchen: kitchen
robot: {base: {xy: [-0.3, 0.9], yaw_deg: 180}, torso: 0.2}
objects:
  bread: {type: bread, on: island, at: [-1.38, 0.85], yaw_deg: 90}
  knife: {type: big_knife, on: island, at: [-1.3, 1.3], yaw_deg: 0}
task: {tree: cut, with: {object: bread}}
expect:
  status: success
  slices: {min: 6}
  thickness_mm: {min: 16, max: 24}
seed: 0
