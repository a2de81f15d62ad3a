name: knife_far_in_at_the_sink
kitchen: kitchen
robot: {base: {xy: [0.73, 0.6], yaw_deg: 0}, torso: 0.2}
objects:
  food: {type: weisswurst, on: sink_area, at: [1.30344, 0.45119], yaw_deg: 349.587625}
  knife: {type: knife, on: sink_area, at: [1.486741, 0.697736], yaw_deg: 277.299813}
task: {tree: cut, with: {object: food}}
expect: {status: success, slices: {min: 2}, thickness_mm: {min: 16, max: 24}}
