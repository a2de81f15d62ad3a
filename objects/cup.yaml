type: cup
doc: An open-topped cup (the thesis' 0.082 x 0.082 x 0.089 m), with beads to pour.
shape: {container: {radius: 0.041, height: 0.089, wall: 0.004}}
mass: 0.12
color: [0.85, 0.9, 0.95, 1.0]
affordances: [pick_up, pour_from, pour_into]
contents: {particles: 60, radius: 0.003}
