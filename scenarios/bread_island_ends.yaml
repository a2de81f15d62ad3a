name: bread_island_ends
doc: >
  The loaf at one end of the island and its knife at the other, 1.6 m apart, neither in reach
  from where the robot stands: it drives to the knife, takes it, drives to the loaf, cuts it,
  and drives back to put the knife down where it was.
kitchen: kitchen
robot: {base: {xy: [-0.3, 0.9], yaw_deg: 180}, torso: 0.2}
objects:
  bread: {type: bread, on: island, at: [-0.9, 0.1], yaw_deg: 90}
  knife: {type: big_knife, on: island, at: [-0.85, 1.75], yaw_deg: -90}
task: {tree: cut, with: {object: bread}}
expect:
  status: success
  slices: {min: 6}
  thickness_mm: {min: 16, max: 24}
seed: 0
