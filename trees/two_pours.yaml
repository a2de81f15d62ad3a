name: two_pours
doc: >
  Two pours one after the other (thesis 6.5 and 6.6: a cup and then a bottle into the same
  cup): each is the pour tree, with its own source, target, arm and side; the second starts
  when the first has put its source back.
params:
  source: {required: true, type: object, doc: the container of the first pour}
  target: {required: true, type: object, doc: the container the first pour goes into}
  arm: {default: auto, doc: "the first pour's arm: left, right or auto"}
  side: {default: auto, doc: "the side of the first pour's target: front, back, left, right or auto"}
  then_source: {required: true, type: object, doc: the container of the second pour}
  then_target: {required: true, type: object, doc: the container the second pour goes into}
  then_arm: {default: auto, doc: "the second pour's arm: left, right or auto"}
  then_side: {default: auto, doc: "the side of the second pour's target: front, back, left, right or auto"}
root:
  sequence:
    children:
      - subtree: {tree: pour, with: {source: $source, target: $target, arm: $arm, side: $side}}
      - subtree: {tree: pour, with: {source: $then_source, target: $then_target, arm: $then_arm, side: $then_side}}
