name: weisswurst_sink
doc: Thesis 6.4 - the weisswurst and the table knife on the sink area.
kitchen: kitchen
robot: {base: {xy: [0.73, 0.6], yaw_deg: 0}, torso: 0.2}
objects:
  weisswurst: {type: weisswurst, on: sink_area, at: [1.35, 0.6], yaw_deg: 90}
  knife: {type: knife, on: sink_area, at: [1.25, 0.3], yaw_deg: 180}
task: {tree: cut, with: {object: weisswurst}}
expect:
  status: success
  slices: {min: 2}
  thickness_mm: {min: 16, max: 24}
