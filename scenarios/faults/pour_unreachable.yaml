name: pour_unreachable
doc: >
  pour_front, but the left arm (the one nearer cup1) cannot be used at all: its joints are
  locked for the whole run, so its IK fails and the right arm pours.
kitchen: kitchen
robot: {base: {xy: [-0.3, 0.9], yaw_deg: 180}, torso: 0.2}
objects:
  cup1: {type: cup, on: island, at: [-0.85, 0.65]}
  cup2: {type: cup, on: island, at: [-0.95, 0.95], contents: {particles: 0, radius: 0.003}}
task: {tree: pour, with: {source: cup1, target: cup2, side: front, arm: left}}
faults:
  - {kind: unreachable, arm: left}
expect: {status: success, poured: {min: 0.9}, spilled: {max: 0.05}, retries: {min: 1}}
