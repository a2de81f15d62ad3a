type: carrot
doc: A food described only by its shape, affordances and tool; every pose is derived.
shape: {box: [0.16, 0.03, 0.03]}
mass: 0.07
color: [0.95, 0.5, 0.1, 1.0]
affordances: [cut, hold]
cut: {tool: knife, thickness: 0.02}
