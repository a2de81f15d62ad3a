name: bread_island_left
doc: Thesis figure 6.3 - at the kitchen island, the knife in the left hand, the loaf held with the right.
kitchen: kitchen
robot: {base: {xy: [-0.3, 0.9], yaw_deg: 180}, torso: 0.2}
objects:
  bread: {type: bread, on: island, at: [-0.95, 0.95], yaw_deg: 90}
  knife: {type: big_knife, on: island, at: [-0.85, 0.55], yaw_deg: -90}
task: {tree: cut, with: {object: bread, arm: left}}
expect:
  status: success
  slices: {min: 6}
  thickness_mm: {min: 16, max: 24}
