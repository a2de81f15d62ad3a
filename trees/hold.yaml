name: hold
doc: Find a food and hold it in place at one end with one gripper.
params:
  object: {required: true, type: object}
  arm: {required: true}
  x: {required: true, doc: where along the food's long side to hold it (m)}
root:
  sequence:
    children:
      - detect: {object: $object}
      - hold: {object: $object, arm: $arm, x: $x}
