type: knife
doc: >
  Table knife (the thesis' mesh extents), standing on its edge as the big knife does (in a
  knife block's slot): x runs from the blade tip (-x) to the handle (+x), z is up, the edge is
  the lower side. Lying flat it could only be taken across its width, and held so to cut, the
  PR2's palm and wrist would reach under the board.
shape: {box: [0.200, 0.009, 0.021]}
mass: 0.05
color: [0.80, 0.80, 0.82, 1.0]
affordances: [cut_with, pick_up]
tool:
  grip: {xyz: [0.06, 0.0, 0.0]}
  edge: {xyz: [-0.05, 0.0, -0.0105], rpy_deg: [0, 0, -90]}  # edge frame: y along the blade to the handle, z to the spine
  pregrasp_height: 0.20
