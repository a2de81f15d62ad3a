name: cut_knocked_away
doc: >
  bread_island, and the big knife slips out of the right gripper during the third slice
  down; as the robot reaches for it, it is knocked 0.9 m along the island, out of reach of
  where the robot stands. The robot lets go of the loaf, drives to where its right arm takes
  the knife, comes back, holds the loaf again and goes on from the third slice.
kitchen: kitchen
robot: {base: {xy: [-0.3, 0.9], yaw_deg: 180}, torso: 0.2}
objects:
  bread: {type: bread, on: island, at: [-0.95, 0.85], yaw_deg: 90}
  knife: {type: big_knife, on: island, at: [-0.85, 1.25], yaw_deg: -90}
task: {tree: cut, with: {object: bread, arm: right}}
faults:
  - {kind: slip, object: knife, at: {node: slice_down, start: 3, after_s: 0.3}}
  - {kind: moved, object: knife, offset: [0.0, 0.9, 0.0], at: {node: pick_up, start: 2}}
expect:
  status: success
  slices: {min: 6}
  thickness_mm: {min: 16, max: 24}
  retries: {min: 1}
