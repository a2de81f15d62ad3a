name: knife_carried_back
kitchen: kitchen
robot: {base: {xy: [-0.3, 0.9], yaw_deg: 180}, torso: 0.2}
objects:
  food: {type: bread, on: island, at: [-0.90724, 1.361122], yaw_deg: 4.230929}
  knife: {type: big_knife, on: island, at: [-1.339955, 1.644946], yaw_deg: 202.220902}
task: {tree: cut, with: {object: food}}
expect: {status: success, slices: {min: 2}, thickness_mm: {min: 16, max: 24}}
