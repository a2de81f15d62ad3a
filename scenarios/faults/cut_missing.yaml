name: cut_missing
doc: >
  bread_island with no bread in the scene: nothing can recover that, so the task fails, and
  the report says where and why ("no bread in the scene") and what was tried (the other arm).
  The expect block asks for exactly that failure: this scenario passes when cutpour tells
  the truth; run with --no-expect, it exits 1.
kitchen: kitchen
robot: {base: {xy: [-0.3, 0.9], yaw_deg: 180}, torso: 0.2}
objects:
  bread: {type: bread, on: island, at: [-0.95, 0.85], yaw_deg: 90}
  knife: {type: big_knife, on: island, at: [-0.85, 1.25], yaw_deg: -90}
task: {tree: cut, with: {object: bread, arm: right}}
faults:
  - {kind: missing, object: bread}
expect:
  status: failure
  slices: {max: 0}
