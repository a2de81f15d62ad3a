name: pour
doc: >
  Pour from a source container into a target (thesis 4.2): pick up the source if it is not
  held, bring its lip over the target from one side, tilt, let it flow, tilt back, check
  what arrived, put the source back. When the arm or side asked for cannot reach, any arm
  and side that can, driving to where the source is in reach and then to where the pour is
  when they are not in reach from where the robot stands, raising the torso when only that
  lets the arm tip the source far enough to empty it; when the target is too far into its
  worktop for a pour from anywhere, put it nearer an edge first; when the arm that takes the
  source does not move, the other one; when the target is not where the source was brought, or
  the way there does not exist any more, look again, plan again and bring it again.
params:
  source: {required: true, type: object, doc: the container to pour from}
  target: {required: true, type: object, doc: the container to pour into}
  arm: {default: auto, doc: "left, right, or auto: the arm holding the source, or a free one"}
  side: {default: auto, doc: "front, back, left, right, or auto: one that reaches"}
  angle_deg: {default: auto, doc: "the tilt at which the contents begin to flow, or auto: from the source's shape"}
  amount: {default: 1.0, type: amount, doc: "what to pour: a fraction of what the source holds (1: all that will come out), or {particles: N}"}
root:
  sequence:
    children:
      - fallback:
          children:
            # from here, as asked, a pour that empties the source
            - resolve_pour: {source: $source, target: $target, arm: $arm, side: $side, angle_deg: $angle_deg,
                             allow_short: false}
            # the arm or side asked for does not reach from here: any that does, from here or
            # from where the robot can drive to, with the torso raised if only that lets the
            # arm tip the source far enough to empty it (one that cannot when there is no other)
            - resolve_pour: {name: any_arm_or_side, source: $source, target: $target, angle_deg: $angle_deg,
                             move: true, raise_torso: true}
            # no pour reaches the target from anywhere (too far in): put it nearer an edge first
            - sequence:
                name: target_nearer
                children:
                  - resolve_pour: {name: where_to_put_the_target, source: $source, target: $target,
                                   angle_deg: $angle_deg, move_target: true}
                  - move_base: {name: to_the_target, pose: "{target_stand}"}
                  - subtree: {tree: pick_up, with: {object: $target, arm: "{target_arm}"}}
                  - subtree: {tree: place, with: {arm: "{target_arm}", at: "{target_at}"}}
                  - resolve_pour: {name: with_the_target_nearer, source: $source, target: $target,
                                   angle_deg: $angle_deg, move: true, raise_torso: true}
      # the torso where the pour was planned (raised, or as it is)
      - move_torso: {name: torso_for_the_pour, height: "{torso}"}
      # where the source is in reach (where it stands, if there), then where the pour is (the
      # same place when one has both in reach)
      - move_base: {name: to_the_source, pose: "{source_stand}"}
      - fallback:
          children:
            - check: {name: already_held, value: "{held}", equals: true}
            - subtree: {tree: pick_up, with: {object: $source, arm: "{pour_arm}", pour: "{pour}"}}
            # that arm does not move, or cannot take the source: plan with the other one
            - sequence:
                name: other_arm
                children:
                  - resolve_pour: {name: without_that_arm, source: $source, target: $target, angle_deg: $angle_deg,
                                   not_arm: "{pour_arm}"}
                  - subtree: {tree: pick_up, with: {object: $source, arm: "{pour_arm}", pour: "{pour}"}}
      # driving with it: over what stands on the worktop, so that where the base stops the
      # source is above the target, not beside it at its height
      - fallback:
          name: carry_if_driving
          children:
            - check: {name: pours_where_taken, value: "{stand}", equals: "{source_stand}"}
            - carry: {arm: "{pour_arm}"}
      - fallback:
          name: to_where_it_pours
          children:
            - move_base: {name: to_the_pour, pose: "{stand}"}
            # the base cannot stand there with the source as it is carried (or cannot get
            # there): another place to pour it from, found with the arms as they hold it
            - sequence:
                name: pour_from_elsewhere
                children:
                  - resolve_pour: {name: where_to_pour_it, source: $source, target: $target, angle_deg: $angle_deg,
                                   move: true, raise_torso: true}
                  - move_base: {name: to_pour_there, pose: "{stand}"}
      # the target is not where the source was brought (it moved): look again, bring it again
      - retry:
          attempts: 3
          child:
            timeout:  # about 8 s when all goes well, the re-plan's thinking included (up to 10 s more when the torso rises)
              seconds: 40
              child:
                sequence:
                  children:
                    - detect: {object: $target}
                    # plan again from where source and target are now, the source as it is held:
                    # the side may change, and the torso may have to rise to empty it
                    - fallback:
                        children:
                          - resolve_pour: {name: replan, source: $source, target: $target, arm: $arm, side: $side,
                                           angle_deg: $angle_deg, raise_torso: true}
                          - resolve_pour: {name: replan_any_side, source: $source, target: $target,
                                           angle_deg: $angle_deg, raise_torso: true}
                    - move_torso: {name: torso_as_replanned, height: "{torso}"}
                    - fallback:
                        children:
                          - approach: {arm: "{pour_arm}", object: $target, pose: tilt_approach, pour: "{pour}"}
                          # no way to that side from here any more: another side
                          - sequence:
                              name: another_side
                              children:
                                - resolve_pour: {source: $source, target: $target, angle_deg: $angle_deg,
                                                 other_than: "{pour}", raise_torso: true}
                                - move_torso: {name: torso_for_that_side, height: "{torso}"}
                                - approach: {arm: "{pour_arm}", object: $target, pose: tilt_approach, pour: "{pour}"}
                    - tilt: {arm: "{pour_arm}", pour: "{pour}", amount: $amount}
      - tilt_back: {arm: "{pour_arm}", pour: "{pour}"}
      - check_pour: {source: $source, target: $target, amount: $amount, pour: "{pour}"}
      # the source back where it was taken (driving back there if that is not here), lifted
      # off the target first
      - retract: {name: lift_off_the_target, arm: "{pour_arm}"}
      - move_base: {name: back_to_the_source, pose: "{source_stand}"}
      - subtree: {tree: place, with: {arm: "{pour_arm}"}}
