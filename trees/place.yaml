name: place
doc: Put what a gripper holds back where it was, then take the arm away.
params:
  arm: {required: true}
root:
  sequence:
    children:
      - place: {arm: $arm}
      - park_arms: {arms: $arm}
