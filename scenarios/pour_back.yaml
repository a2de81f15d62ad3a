name: pour_back
doc: Pour cup1 into cup2 from the back side of cup2 (as the robot sees it), reaching across.
kitchen: kitchen
robot: {base: {xy: [-0.3, 0.9], yaw_deg: 180}, torso: 0.2}
objects:
  cup1: {type: cup, on: island, at: [-0.85, 0.65]}
  cup2: {type: cup, on: island, at: [-0.95, 0.95], contents: {particles: 0, radius: 0.003}}
task: {tree: pour, with: {source: cup1, target: cup2, side: back}}
expect: {status: success, poured: {min: 0.9}, spilled: {max: 0.05}}
