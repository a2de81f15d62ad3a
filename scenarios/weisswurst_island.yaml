name: weisswurst_island
doc: Thesis 6.3 - a weisswurst nearer the middle of the island, cut with the table knife.
kitchen: kitchen
robot: {base: {xy: [-0.3, 0.9], yaw_deg: 180}, torso: 0.2}
objects:
  weisswurst: {type: weisswurst, on: island, at: [-0.92, 0.88], yaw_deg: 90}
  knife: {type: knife, on: island, at: [-0.82, 1.2], yaw_deg: 0}
task: {tree: cut, with: {object: weisswurst}}
expect:
  status: success
  slices: {min: 2}
  thickness_mm: {min: 16, max: 24}
