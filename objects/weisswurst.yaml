type: weisswurst
doc: A Bavarian white sausage (the thesis' mesh extents), cut with the normal knife (thesis table 4.2).
shape: {box: [0.110, 0.044, 0.032]}
mass: 0.08
color: [0.93, 0.90, 0.82, 1.0]
affordances: [cut, hold, pick_up]
cut: {tool: knife, thickness: 0.02, skip_last: 3}
poses:
  hold:       {xyz: [0.04, 0.0, 0.0], rpy_deg: [0, 90, 0]}
  slice_up:   {xyz: [0.0, 0.0, 0.037]}
  slice_down: {xyz: [0.0, 0.0, 0.002]}   # 2 mm above the board, as a blade may go (the thesis: 1 mm)
