name: pour_moved
doc: >
  pour_front, and cup1 is pushed 3 cm aside while the gripper reaches for it: the fingers
  close on nothing, the robot looks again and picks it up where it now is.
kitchen: kitchen
robot: {base: {xy: [-0.3, 0.9], yaw_deg: 180}, torso: 0.2}
objects:
  cup1: {type: cup, on: island, at: [-0.85, 0.65]}
  cup2: {type: cup, on: island, at: [-0.95, 0.95], contents: {particles: 0, radius: 0.003}}
task: {tree: pour, with: {source: cup1, target: cup2, side: front}}
faults:
  - {kind: moved, object: cup1, offset: [0.03, -0.03, 0.0], at: {node: pick_up, start: 1, after_s: 0.5}}
expect: {status: success, poured: {min: 0.9}, spilled: {max: 0.05}, retries: {min: 1}}
