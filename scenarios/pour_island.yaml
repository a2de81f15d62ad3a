name: pour_island
doc: >
  Thesis 6.5 - at the kitchen island, pour the beads of cup1 into cup2 with the left arm,
  then those of the bottle into cup2 with the right arm.
kitchen: kitchen
robot: {base: {xy: [-0.3, 0.9], yaw_deg: 180}, torso: 0.2}
objects:
  cup1: {type: cup, on: island, at: [-0.9, 0.7]}
  cup2: {type: cup, on: island, at: [-0.95, 0.95], contents: {particles: 0, radius: 0.003}}
  bottle: {type: bottle, on: island, at: [-0.85, 1.2]}
task:
  tree: two_pours
  with: {source: cup1, target: cup2, arm: left, then_source: bottle, then_target: cup2, then_arm: right}
expect:
  status: success
  poured: {min: 0.9}
  spilled: {max: 0.05}
