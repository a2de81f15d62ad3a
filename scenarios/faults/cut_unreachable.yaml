name: cut_unreachable
doc: >
  bread_island, and the right arm's joints lock during the second approach to a slice (its
  IK fails while that approach runs): the slice is tried again once the arm moves again.
kitchen: kitchen
robot: {base: {xy: [-0.3, 0.9], yaw_deg: 180}, torso: 0.2}
objects:
  bread: {type: bread, on: island, at: [-0.95, 0.85], yaw_deg: 90}
  knife: {type: big_knife, on: island, at: [-0.85, 1.25], yaw_deg: -90}
task: {tree: cut, with: {object: bread, arm: right}}
faults:
  - {kind: unreachable, arm: right, lasts: node, at: {node: approach, start: 2}}
expect:
  status: success
  slices: {min: 6}
  thickness_mm: {min: 16, max: 24}
  retries: {min: 1}
