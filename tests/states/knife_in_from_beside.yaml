name: knife_in_from_beside
kitchen: kitchen
robot: {base: {xy: [0.73, 0.6], yaw_deg: 0}, torso: 0.2}
objects:
  food: {type: weisswurst, on: sink_area, at: [1.439915, 0.284724], yaw_deg: 135.838093}
  knife: {type: knife, on: sink_area, at: [1.227972, 0.631354], yaw_deg: 314.953429}
task: {tree: cut, with: {object: food}}
expect: {status: success, slices: {min: 2}, thickness_mm: {min: 16, max: 24}}
