type: knife
doc: Table knife (the thesis' mesh extents). x runs from the blade tip (-x) to the handle (+x).
shape: {box: [0.200, 0.021, 0.009]}
mass: 0.05
color: [0.80, 0.80, 0.82, 1.0]
affordances: [cut_with, pick_up]
tool:
  grip: {xyz: [0.06, 0.0, 0.0]}
  edge: {xyz: [-0.05, 0.0, -0.0045]}
  pregrasp_height: 0.20
