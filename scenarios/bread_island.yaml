name: bread_island
doc: Thesis 6.1 - the PR2 at the kitchen island picks up the big knife with its right arm, holds the loaf at its left end with the left arm, and cuts it into slices.
kitchen: kitchen
robot: {base: {xy: [-0.3, 0.9], yaw_deg: 180}, torso: 0.2}
objects:
  bread: {type: bread, on: island, at: [-0.95, 0.85], yaw_deg: 90}
  knife: {type: big_knife, on: island, at: [-0.85, 1.25], yaw_deg: -90}
task: {tree: cut, with: {object: bread, arm: right}}
expect:
  status: success
  slices: {min: 6}
  thickness_mm: {min: 16, max: 24}
seed: 0
