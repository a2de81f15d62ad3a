name: kitchen
doc: >
  The IAI kitchen of the thesis, reduced to what the tasks touch: the kitchen island and the
  sink area facing each other across the room (the robot turns 180 degrees between them).
  These two surfaces stay where they are, so scenarios written elsewhere stay valid.
floor: {x: [-2.6, 1.8], y: [-1.2, 3.0]}   # the room, up to the wall behind the sink area
surfaces:
  sink_area: {center: [1.425, 0.7], size: [0.65, 2.6], height: 0.90}
  island:    {center: [-1.13, 0.9], size: [0.90, 2.2], height: 0.90}
walls:
  - {center: [1.85, 0.7], size: [0.1, 3.4], height: 2.0}
sink:
  surface: sink_area
  center: [1.425, 1.55]
  size: [0.45, 0.5]
  depth: 0.2
