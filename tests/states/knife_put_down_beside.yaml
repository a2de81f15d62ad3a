name: knife_put_down_beside
kitchen: kitchen
robot: {base: {xy: [0.73, 0.6], yaw_deg: 0}, torso: 0.2}
objects:
  food: {type: bread, on: sink_area, at: [1.473257, 1.057325], yaw_deg: 218.098228}
  knife: {type: big_knife, on: sink_area, at: [1.305828, 0.861245], yaw_deg: 304.665529}
task: {tree: cut, with: {object: food}}
expect: {status: success, slices: {min: 2}, thickness_mm: {min: 16, max: 24}}
