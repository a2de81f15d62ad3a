name: pour_quarter
doc: >
  A quarter of cup1's beads into cup2 at the sink area, by feel (the same tree as a full pour,
  with `amount: 0.25`).
kitchen: kitchen
robot: {base: {xy: [0.73, 0.6], yaw_deg: 0}, torso: 0.2}
objects:
  cup1: {type: cup, on: sink_area, at: [1.3, 0.9]}
  cup2: {type: cup, on: sink_area, at: [1.35, 0.6], contents: {particles: 0, radius: 0.003}}
task: {tree: pour, with: {source: cup1, target: cup2, amount: 0.25}}
expect: {status: success, poured: {min: 0.2, max: 0.3}, amount: {within: 0.05, or_beads: 2}, spilled: {max: 0.02}}
