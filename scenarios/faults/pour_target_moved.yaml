name: pour_target_moved
doc: >
  pour_front, and cup2 is moved 4 cm while cup1 is carried over it: before tipping, the
  robot sees the lip is not where cup2 wants it, looks again and brings cup1 over cup2
  where it now stands (seed 003: replan when the world changes).
kitchen: kitchen
robot: {base: {xy: [-0.3, 0.9], yaw_deg: 180}, torso: 0.2}
objects:
  cup1: {type: cup, on: island, at: [-0.85, 0.65]}
  cup2: {type: cup, on: island, at: [-0.95, 0.95], contents: {particles: 0, radius: 0.003}}
task: {tree: pour, with: {source: cup1, target: cup2, side: front}}
faults:
  - {kind: moved, object: cup2, offset: [-0.04, 0.0, 0.0], at: {node: approach, start: 1, after_s: 1.0}}
expect: {status: success, poured: {min: 0.9}, spilled: {max: 0.05}, retries: {min: 1}}
