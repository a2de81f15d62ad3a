type: bottle
doc: A bottle with a neck (the thesis' 0.071 x 0.073 x 0.181 m), with beads to pour.
shape: {container: {radius: 0.036, height: 0.13, wall: 0.003, neck: {radius: 0.014, height: 0.051, shoulder: 0.04}}}
mass: 0.25
color: [0.3, 0.6, 0.35, 1.0]
affordances: [pick_up, pour_from]
contents: {particles: 40, radius: 0.003}
