name: bread_sink
doc: Thesis 6.2 - the robot turned 180 degrees, bread and big knife on the sink area.
kitchen: kitchen
robot: {base: {xy: [0.73, 0.6], yaw_deg: 0}, torso: 0.2}
objects:
  bread: {type: bread, on: sink_area, at: [1.38, 0.65], yaw_deg: 90}
  knife: {type: big_knife, on: sink_area, at: [1.28, 0.25], yaw_deg: 90}
task: {tree: cut, with: {object: bread}}
expect:
  status: success
  slices: {min: 6}
  thickness_mm: {min: 16, max: 24}
