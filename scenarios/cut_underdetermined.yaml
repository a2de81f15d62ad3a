name: cut_underdetermined
doc: >
  An underdetermined cut: only the object is named. The tool comes from the bread's
  knowledge, the knife arm is a free arm, the slices from its bounding box; the loaf lies
  turned on the sink area, the knife elsewhere.
kitchen: kitchen
robot: {base: {xy: [0.73, 0.6], yaw_deg: 0}, torso: 0.2}
objects:
  bread: {type: bread, on: sink_area, at: [1.36, 0.7], yaw_deg: 75}
  knife: {type: big_knife, on: sink_area, at: [1.25, 0.3], yaw_deg: 120}
task: {tree: cut, with: {object: bread}}
expect:
  status: success
  slices: {min: 6}
  thickness_mm: {min: 16, max: 24}
