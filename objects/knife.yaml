type: knife
doc: >
  Table knife (the thesis' mesh extents), lying flat. x runs from the blade tip (-x) to the
  handle (+x), the edge is its -y side; held, it is turned on its side to cut.
shape: {box: [0.200, 0.021, 0.009]}
mass: 0.05
color: [0.80, 0.80, 0.82, 1.0]
affordances: [cut_with, pick_up]
tool:
  grip: {xyz: [0.06, 0.0, 0.0]}
  edge: {xyz: [-0.05, -0.0105, 0.0], rpy_deg: [-90, -90, 0]}  # edge frame: y along the blade to the handle, z to the spine
  pregrasp_height: 0.20
