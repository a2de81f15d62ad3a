name: cut_slip
doc: >
  bread_island, and the big knife slips out of the right gripper during the third slice
  down: the robot feels its fingers close on nothing, picks the knife up again from where it
  fell and goes on from the third slice.
kitchen: kitchen
robot: {base: {xy: [-0.3, 0.9], yaw_deg: 180}, torso: 0.2}
objects:
  bread: {type: bread, on: island, at: [-0.95, 0.85], yaw_deg: 90}
  knife: {type: big_knife, on: island, at: [-0.85, 1.25], yaw_deg: -90}
task: {tree: cut, with: {object: bread, arm: right}}
faults:
  - {kind: slip, object: knife, at: {node: slice_down, start: 3, after_s: 0.3}}
expect:
  status: success
  slices: {min: 6}
  thickness_mm: {min: 16, max: 24}
  retries: {min: 1}
