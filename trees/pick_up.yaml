name: pick_up
doc: Find an object and pick it up with one gripper, trying the grasp again if it fails.
params:
  object: {required: true, doc: the object to pick up}
  arm: {required: true, doc: left or right}
root:
  sequence:
    children:
      - detect: {object: $object}
      - retry:
          attempts: 2
          child: {pick_up: {object: $object, arm: $arm}}
