type: bowl
doc: >
  A small, low bowl (86 mm across, 55 mm high), as wide as the PR2's gripper opens around it,
  with beads to pour. No pour angle or pose is written: its shape decides them.
shape: {container: {radius: 0.043, height: 0.055, wall: 0.004}}
mass: 0.15
color: [0.95, 0.85, 0.6, 1.0]
affordances: [pick_up, pour_from, pour_into]
contents: {particles: 50, radius: 0.003}
