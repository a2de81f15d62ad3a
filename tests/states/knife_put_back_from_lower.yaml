name: knife_put_back_from_lower
kitchen: kitchen
robot: {base: {xy: [0.73, 0.6], yaw_deg: 0}, torso: 0.2}
objects:
  food: {type: bread, on: sink_area, at: [1.300723, 0.175378], yaw_deg: 83.875529}
  knife: {type: big_knife, on: sink_area, at: [1.269769, 1.127101], yaw_deg: 327.982382}
task: {tree: cut, with: {object: food}}
expect: {status: success, slices: {min: 2}, thickness_mm: {min: 16, max: 24}}
