name: pour_half
doc: >
  Half of cup1's beads into cup2, by feel: the tilt stops where the wrist feels the flow
  begin, backs off so that the beads trickle, and tilts back once what has gone and what is
  still coming make half.
kitchen: kitchen
robot: {base: {xy: [-0.3, 0.9], yaw_deg: 180}, torso: 0.2}
objects:
  cup1: {type: cup, on: island, at: [-0.85, 0.65]}
  cup2: {type: cup, on: island, at: [-0.95, 0.95], contents: {particles: 0, radius: 0.003}}
task: {tree: pour, with: {source: cup1, target: cup2, amount: 0.5}}
expect: {status: success, poured: {min: 0.45, max: 0.55}, amount: {within: 0.05, or_beads: 2}, spilled: {max: 0.02}}
