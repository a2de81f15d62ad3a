name: pour_unreachable
doc: >
  pour_front with cup1 a little further left (where the robot takes it with its left arm), but
  the left arm does not move at all: its joints stay where they are whatever is commanded. The
  robot finds out from the joint states when it reaches for cup1, and the right arm pours.
kitchen: kitchen
robot: {base: {xy: [-0.3, 0.9], yaw_deg: 180}, torso: 0.2}
objects:
  cup1: {type: cup, on: island, at: [-0.9, 0.7]}
  cup2: {type: cup, on: island, at: [-0.95, 0.95], contents: {particles: 0, radius: 0.003}}
task: {tree: pour, with: {source: cup1, target: cup2, side: front}}
faults:
  - {kind: unreachable, arm: left}
expect: {status: success, poured: {min: 0.9}, spilled: {max: 0.05}, retries: {min: 1}}
