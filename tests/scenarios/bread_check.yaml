name: bread_check
doc: A scenario that only validates (tests of bt-run validate); the runnable ones live in scenarios/.
kitchen: kitchen
robot: {base: {xy: [-0.3, 0.9], yaw_deg: 180}, torso: 0.2}
objects:
  bread: {type: bread, on: island, at: [-0.95, 0.9], yaw_deg: 0}
  knife: {type: big_knife, on: island, at: [-0.9, 0.55]}
tree_dirs: [../trees]
task: {tree: pause_then_succeed, with: {seconds: 1.0}}
expect:
  status: success
  slices: {min: 6}
seed: 0
