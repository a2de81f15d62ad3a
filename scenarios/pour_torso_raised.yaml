name: pour_torso_raised
doc: >
  The empty cup2 near the island's far end, 0.45 m in from the robot's edge: from every place
  along the edges an arm reaches the tilt over it, but with the torso at 0.2 m none can tip
  the cup the 30 degrees further that empty it (the wrist at the end of its flex, the upper
  arm raised to its limit). The robot raises its torso to its top (0.31 m), takes cup1, drives
  to the island's end and pours it all there.
kitchen: kitchen
robot: {base: {xy: [-0.3, 0.9], yaw_deg: 180}, torso: 0.2}
objects:
  cup1: {type: cup, on: island, at: [-0.857, 1.222]}
  cup2: {type: cup, on: island, at: [-1.127, 1.866], contents: {particles: 0, radius: 0.003}}
task: {tree: pour, with: {source: cup1, target: cup2}}
expect:
  status: success
  poured: {min: 0.9}
  spilled: {max: 0.05}
