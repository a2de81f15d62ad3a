name: turned_weisswurst_at_the_sink
kitchen: kitchen
robot: {base: {xy: [0.73, 0.6], yaw_deg: 0}, torso: 0.2}
objects:
  food: {type: weisswurst, on: sink_area, at: [1.406641, 0.372324], yaw_deg: 165.614192}
  knife: {type: knife, on: sink_area, at: [1.33496, 0.621112], yaw_deg: 211.770717}
task: {tree: cut, with: {object: food}}
expect: {status: success, slices: {min: 2}, thickness_mm: {min: 16, max: 24}}
