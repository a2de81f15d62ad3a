name: pour_underdetermined
doc: >
  An underdetermined pour: only the source and the target are named. The arm is a free one
  that reaches, the side of the target the first whose tilt it reaches, the angle the cup's
  knowledge (100 degrees); the cups stand turned at the sink area.
kitchen: kitchen
robot: {base: {xy: [0.73, 0.6], yaw_deg: 0}, torso: 0.2}
objects:
  mug: {type: cup, on: sink_area, at: [1.33, 0.35], yaw_deg: 30}
  bowl: {type: cup, on: sink_area, at: [1.38, 0.62], yaw_deg: -20, contents: {particles: 0, radius: 0.003}}
task: {tree: pour, with: {source: mug, target: bowl}}
expect: {status: success, poured: {min: 0.9}, spilled: {max: 0.05}}
