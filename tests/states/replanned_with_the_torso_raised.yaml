name: replanned_with_the_torso_raised
kitchen: kitchen
robot: {base: {xy: [0.73, 0.6], yaw_deg: 0}, torso: 0.2}
objects:
  cup1: {type: cup, on: sink_area, at: [1.477252, 0.229813]}
  cup2: {type: cup, on: sink_area, at: [1.492421, -0.087768], contents: {particles: 0, radius: 0.003}}
task: {tree: pour, with: {source: cup1, target: cup2}}
expect: {status: success, poured: {min: 0.9}, spilled: {max: 0.05}}
