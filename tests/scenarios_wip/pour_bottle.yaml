name: pour_bottle
doc: "Work in progress (issue 5): the beads stay in the bottle at 100 degrees. Pour the bottle into cup2 with the right arm."
kitchen: kitchen
robot: {base: {xy: [-0.3, 0.9], yaw_deg: 180}, torso: 0.2}
objects:
  bottle: {type: bottle, on: island, at: [-0.85, 1.2]}
  cup2: {type: cup, on: island, at: [-0.95, 0.95], contents: {particles: 0, radius: 0.003}}
task: {tree: pour, with: {source: bottle, target: cup2, arm: right}}
expect: {status: success, poured: {min: 0.9}, spilled: {max: 0.05}}
