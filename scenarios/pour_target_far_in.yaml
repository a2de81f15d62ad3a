name: pour_target_far_in
doc: >
  The empty cup2 0.42 m into the island (0.48 m from its far side), further in than a pour
  reaches from any edge: the robot takes cup2 and puts it down 0.2 m in from the near edge,
  beside cup1, then pours cup1 into it.
kitchen: kitchen
robot: {base: {xy: [-0.3, 0.9], yaw_deg: 180}, torso: 0.2}
objects:
  cup1: {type: cup, on: island, at: [-0.85, 0.6]}
  cup2: {type: cup, on: island, at: [-1.10, 1.0], contents: {particles: 0, radius: 0.003}}
task: {tree: pour, with: {source: cup1, target: cup2}}
expect:
  status: success
  poured: {min: 0.9}
  spilled: {max: 0.05}
