name: place
doc: >
  Put what a gripper holds back where it was (or at `at`, on the worktop it was taken from),
  then take the arm away.
params:
  arm: {required: true}
  at: {default: null, doc: "[x, y] where to put it instead, usually \"{target_at}\" (null: where it was taken)"}
root:
  sequence:
    children:
      - place: {arm: $arm, at: $at}
      - park_arms: {arms: $arm}
