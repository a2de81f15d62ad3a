name: pour_noise_half
doc: >
  pour_half with a noisy wrist: every force reading is off by Gaussian noise of 0.02 N, a
  bead's weight (and detection by 3 mm and 1 degree). The tilt measures the noise while it
  weighs the source and averages as many readings as bring it down to a quarter of a bead, so
  that no noisy reading starts the flow or ends the pour before half has gone.
kitchen: kitchen
robot: {base: {xy: [-0.3, 0.9], yaw_deg: 180}, torso: 0.2}
objects:
  cup1: {type: cup, on: island, at: [-0.85, 0.65]}
  cup2: {type: cup, on: island, at: [-0.95, 0.95], contents: {particles: 0, radius: 0.003}}
task: {tree: pour, with: {source: cup1, target: cup2, amount: 0.5}}
faults:
  - {kind: noise, sigma_m: 0.003, sigma_deg: 1.0, force_n: 0.02}
expect: {status: success, poured: {min: 0.45, max: 0.55}, amount: {within: 0.05, or_beads: 2}, spilled: {max: 0.02}}
seed: 2
