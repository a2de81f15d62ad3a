name: cut_tough
doc: >
  bread_island with a crust that resists: from the fourth slice on the blade stops 15 mm
  above the board, twice; the cut tree slices again, then saws through (seed 002's retry
  with a changed trajectory).
kitchen: kitchen
robot: {base: {xy: [-0.3, 0.9], yaw_deg: 180}, torso: 0.2}
objects:
  bread: {type: bread, on: island, at: [-0.95, 0.85], yaw_deg: 90}
  knife: {type: big_knife, on: island, at: [-0.85, 1.25], yaw_deg: -90}
task: {tree: cut, with: {object: bread, arm: right}}
faults:
  - {kind: tough, object: bread, resists: 2, short_mm: 15, at: {node: slice_down, start: 4}}
expect:
  status: success
  slices: {min: 6}
  thickness_mm: {min: 16, max: 24}
  retries: {min: 1}
