type: bread
doc: Loaf of bread (the thesis' mesh extents). x is the long side, y points away from the robot, z is up.
shape: {box: [0.262, 0.097, 0.065]}
mass: 0.35
color: [0.80, 0.60, 0.35, 1.0]
affordances: [cut, hold, pick_up]
cut: {tool: big_knife, thickness: 0.02, skip_last: 3}
poses:                               # the thesis' poses; derived from the box when absent
  hold:       {xyz: [0.1, 0.0, 0.0], rpy_deg: [0, 90, 0]}
  slice_up:   {xyz: [0.0, 0.0, 0.085]}
  slice_down: {xyz: [0.0, 0.0, 0.002]}
