name: cut
doc: >
  Slice a food held by one gripper with a knife held by the other (thesis 4.1): pick up the
  knife, hold the food at one end, then approach, slice down and slice up once per slice,
  retrying a slice that did not go through, then sawing it; a knife that slipped out of the
  gripper is picked up again (driving to it, the food let go of, when it fell out of reach)
  and the cut goes on from the slice it was on; finally put the knife back. When the arm asked for cannot reach the knife, the food's end or the slices,
  the other arm is used; when no cut reaches the food from anywhere, it is first put nearer an
  edge.
params:
  object: {required: true, type: object, doc: the food to cut}
  tool: {default: auto, doc: "the knife, or auto: the food's cut.tool"}
  arm: {default: auto, doc: "the knife arm, or auto: a free arm that reaches"}
  thickness: {default: auto, doc: "slice thickness (m), or auto: from the knowledge"}
root:
  sequence:
    children:
      - fallback:
          children:
            - resolve_cut: {object: $object, tool: $tool, arm: $arm, thickness: $thickness, move: false}
            # the arm asked for cannot reach from here: any free arm that can, from here or from
            # where the robot can drive to
            - resolve_cut: {name: other_arm, object: $object, tool: $tool, arm: auto, thickness: $thickness}
            # no cut reaches the food from anywhere (too far in): put it nearer an edge first
            - sequence:
                name: food_nearer
                children:
                  - resolve_cut: {name: where_to_put_the_food, object: $object, tool: $tool, arm: auto,
                                  thickness: $thickness, move_food: true}
                  - move_base: {name: to_the_food_to_move, pose: "{food_stand}"}
                  - subtree: {tree: pick_up, with: {object: $object, arm: "{food_arm}"}}
                  - subtree: {tree: place, with: {arm: "{food_arm}", at: "{food_at}"}}
                  - resolve_cut: {name: with_the_food_nearer, object: $object, tool: $tool, arm: auto,
                                  thickness: $thickness}
      # where the knife is in reach (where it stands, if there), then where the food and the
      # slices are (the same place when one has all in reach)
      - move_base: {name: to_the_knife, pose: "{knife_stand}"}
      - subtree: {tree: pick_up, with: {object: "{tool}", arm: "{knife_arm}"}}
      - park_arms: {arms: free}
      - move_base: {name: to_the_food, pose: "{stand}"}
      - fallback:
          name: hold_the_food
          children:
            - subtree: {tree: hold, with: {object: $object, arm: "{hold_arm}", x: "{hold_x}"}}
            # the arm that took the knife (across the robot, at the end of its reach) is in the
            # way of the hand coming to hold: park it, knife in hand, and hold again
            - sequence:
                name: knife_arm_out_of_the_way
                children:
                  - park_arms: {name: park_the_knife_arm, arms: "{knife_arm}"}
                  - subtree: {tree: hold, with: {object: $object, arm: "{hold_arm}", x: "{hold_x}"}}
      - for_each:
          items: "{slices}"
          as: slice
          child:
            # the knife slipped out of the gripper: pick it up again and go on from this slice
            recover:
              attempts: 3
              child:
                fallback:
                  children:
                    - retry:
                        attempts: 2
                        child:
                          timeout:  # a slice takes about 1.5 s and a few ticks of planning: one stuck for 20 s has failed
                            seconds: 20
                            child:
                              sequence:
                                children:
                                  - holding: {arm: "{knife_arm}", object: "{tool}"}
                                  - approach: {arm: "{knife_arm}", object: $object, slice: "{slice}"}
                                  - slice_down: {arm: "{knife_arm}", object: $object, slice: "{slice}"}
                                  - slice_up: {arm: "{knife_arm}", object: $object, slice: "{slice}"}
                    # a tough food stopped the blade twice: saw through it
                    - sequence:
                        name: saw
                        children:
                          - holding: {arm: "{knife_arm}", object: "{tool}"}
                          - approach: {arm: "{knife_arm}", object: $object, slice: "{slice}"}
                          - slice_down: {arm: "{knife_arm}", object: $object, slice: "{slice}", saw: true}
                          - slice_up: {arm: "{knife_arm}", object: $object, slice: "{slice}"}
              recovery:
                fallback:
                  children:
                    - holding: {arm: "{knife_arm}", object: "{tool}"}
                    - subtree: {tree: pick_up, with: {object: "{tool}", arm: "{knife_arm}"}}
                    # it fell out of reach: let go of the food, drive to where the knife arm
                    # takes it, and come back to hold the food again
                    - sequence:
                        name: fetch_the_knife
                        children:
                          - release: {arm: "{hold_arm}"}
                          - retract: {arm: "{hold_arm}"}
                          - resolve_pick_up: {object: "{tool}", arm: "{knife_arm}"}
                          - move_base: {name: to_the_fallen_knife, pose: "{take_stand}"}
                          - subtree: {tree: pick_up, with: {object: "{tool}", arm: "{knife_arm}"}}
                          - park_arms: {arms: free}
                          - move_base: {name: back_to_the_food, pose: "{stand}"}
                          - subtree: {tree: hold, with: {object: $object, arm: "{hold_arm}", x: "{hold_x}"}}
      - retract: {arm: "{knife_arm}"}
      - release: {arm: "{hold_arm}"}
      - retract: {arm: "{hold_arm}"}
      # the free hand out of the way of the knife going back, when the way there is clear
      - force_success:
          child: {park_arms: {name: park_the_free_arm, arms: free}}
      # driving back with it: the knife, turned as it is, over the slices, and the arm with it
      # (the retract leaves it as low as the slice's top allowed)
      - fallback:
          name: carry_the_knife_if_driving
          children:
            - check: {name: knife_put_back_here, value: "{knife_stand}", equals: "{stand}"}
            - carry: {name: carry_the_knife, arm: "{knife_arm}"}
      # the knife back where it was taken (driving back there if that is not here)
      - move_base: {name: back_to_the_knife, pose: "{knife_stand}"}
      - subtree: {tree: place, with: {arm: "{knife_arm}"}}
