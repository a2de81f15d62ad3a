name: knife_swung_across
kitchen: kitchen
robot: {base: {xy: [0.73, 0.6], yaw_deg: 0}, torso: 0.2}
objects:
  food: {type: bread, on: sink_area, at: [1.220757, 0.8591], yaw_deg: 8.805039}
  knife: {type: big_knife, on: sink_area, at: [1.459799, -0.174124], yaw_deg: 3.698738}
task: {tree: cut, with: {object: food}}
expect: {status: success, slices: {min: 2}, thickness_mm: {min: 16, max: 24}}
