name: pour_missing
doc: >
  pour_front with no cup2 to pour into: the pour fails at once, saying so, before the robot
  moves (and with --no-expect the run exits 1).
kitchen: kitchen
robot: {base: {xy: [-0.3, 0.9], yaw_deg: 180}, torso: 0.2}
objects:
  cup1: {type: cup, on: island, at: [-0.85, 0.65]}
  cup2: {type: cup, on: island, at: [-0.95, 0.95], contents: {particles: 0, radius: 0.003}}
task: {tree: pour, with: {source: cup1, target: cup2, side: front}}
faults:
  - {kind: missing, object: cup2}
expect: {status: failure, sim_time_s: {max: 0.1}}
