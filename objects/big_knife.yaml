type: big_knife
doc: >
  Bread knife (the thesis' mesh extents). y runs from the blade tip (-y) to the handle (+y),
  z is up, the edge is the lower side of the blade.
shape: {box: [0.012, 0.372, 0.035]}
mass: 0.15
color: [0.75, 0.75, 0.78, 1.0]
affordances: [cut_with, pick_up]
tool:
  grip: {xyz: [0.0, 0.06, -0.015]}   # the thesis' front grasp
  edge: {xyz: [0.0, -0.09, -0.0175]} # middle of the blade's edge
  pregrasp_height: 0.20
