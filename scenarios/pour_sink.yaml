name: pour_sink
doc: >
  Thesis 6.6 - the robot turned 180 degrees, at the sink area: pour the bottle into cup2, then
  cup1 into cup2 from the back of cup2 (reaching across it).
kitchen: kitchen
robot: {base: {xy: [0.73, 0.6], yaw_deg: 0}, torso: 0.2}
objects:
  bottle: {type: bottle, on: sink_area, at: [1.3, 0.3]}
  cup2: {type: cup, on: sink_area, at: [1.35, 0.6], contents: {particles: 0, radius: 0.003}}
  cup1: {type: cup, on: sink_area, at: [1.3, 0.9]}
task:
  tree: two_pours
  with: {source: bottle, target: cup2, then_source: cup1, then_target: cup2, then_side: back}
expect:
  status: success
  poured: {min: 0.9}
  spilled: {max: 0.05}
