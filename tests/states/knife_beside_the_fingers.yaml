name: knife_beside_the_fingers
kitchen: kitchen
robot: {base: {xy: [-0.3, 0.9], yaw_deg: 180}, torso: 0.2}
objects:
  food: {type: weisswurst, on: island, at: [-1.229601, 0.39548], yaw_deg: 174.081052}
  knife: {type: knife, on: island, at: [-1.388085, 0.138093], yaw_deg: 334.751128}
task: {tree: cut, with: {object: food}}
expect: {status: success, slices: {min: 2}, thickness_mm: {min: 16, max: 24}}
