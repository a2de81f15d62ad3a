name: pour_bowl
doc: >
  All of a bowl's beads into a cup: the bowl's knowledge gives no pour angle and no pose, so
  where its beads begin to flow and how far to tip it to empty it come from its shape.
kitchen: kitchen
robot: {base: {xy: [-0.3, 0.9], yaw_deg: 180}, torso: 0.2}
objects:
  bowl: {type: bowl, on: island, at: [-0.85, 0.65]}
  cup2: {type: cup, on: island, at: [-0.95, 0.95], contents: {particles: 0, radius: 0.003}}
task: {tree: pour, with: {source: bowl, target: cup2}}
expect: {status: success, poured: {min: 0.95, max: 1.0}, amount: {within: 0.05, or_beads: 2}, spilled: {max: 0.02}}
