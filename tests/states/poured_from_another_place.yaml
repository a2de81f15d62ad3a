name: poured_from_another_place
kitchen: kitchen
robot: {base: {xy: [-0.3, 0.9], yaw_deg: 180}, torso: 0.2}
objects:
  cup1: {type: cup, on: island, at: [-1.354696, 1.853876]}
  cup2: {type: cup, on: island, at: [-0.801772, 1.143999], contents: {particles: 0, radius: 0.003}}
task: {tree: pour, with: {source: cup1, target: cup2}}
expect: {status: success, poured: {min: 0.9}, spilled: {max: 0.05}}
