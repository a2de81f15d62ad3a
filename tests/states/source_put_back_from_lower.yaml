name: source_put_back_from_lower
kitchen: kitchen
robot: {base: {xy: [0.73, 0.6], yaw_deg: 0}, torso: 0.2}
objects:
  cup1: {type: cup, on: sink_area, at: [1.297832, 0.258954]}
  cup2: {type: cup, on: sink_area, at: [1.481447, 0.653516], contents: {particles: 0, radius: 0.003}}
task: {tree: pour, with: {source: cup1, target: cup2}}
expect: {status: success, poured: {min: 0.9}, spilled: {max: 0.05}}
