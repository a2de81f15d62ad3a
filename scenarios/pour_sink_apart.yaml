name: pour_sink_apart
doc: >
  Two cups 1.5 m apart along the sink area, neither in reach from where the robot stands:
  it drives to where it can take cup1, then to where it can pour into cup2, and back to put
  cup1 down where it was.
kitchen: kitchen
robot: {base: {xy: [0.73, 0.6], yaw_deg: 0}, torso: 0.2}
objects:
  cup1: {type: cup, on: sink_area, at: [1.3, -0.45]}
  cup2: {type: cup, on: sink_area, at: [1.3, 1.05], contents: {particles: 0, radius: 0.003}}
task: {tree: pour, with: {source: cup1, target: cup2}}
expect:
  status: success
  poured: {min: 0.9}
  spilled: {max: 0.05}
