name: pick_up
doc: >
  Find an object and pick it up with one gripper; when the grasp closes on nothing (the
  object moved, or was seen a little off), look again and try again.
params:
  object: {required: true, type: object, doc: the object to pick up}
  arm: {required: true, doc: left or right}
  pour: {default: null, doc: "for a container, the pour it is for (\"{pour}\"): taken from the side away from the target"}
root:
  retry:
    attempts: 3
    child:
      sequence:
        children:
          - detect: {object: $object}
          - pick_up: {object: $object, arm: $arm, pour: $pour}
