name: pour_sink
doc: >
  A full cup poured, a quarter, half or all of it, into an empty one, each anywhere on the sink area (the basin left out) that is 0.12 m from its
  edges and within 0.40 m of an edge the robot could stand at, at least 0.25 m apart; the
  robot where pour_sink puts it. A case succeeds when what arrives is the amount asked (a quarter, half or all
  of it, drawn) within 0.05 of the cup's beads or 2 beads, whichever is more, and at most 2%
  are spilled (issue 15). A baseline that the issues after this one are judged on (docs/sweeps.md).
scenario: pour_sink
cases: 200
seed: 7
vary:
  objects:
    choice:
      - {cup1: {type: cup, on: sink_area, at: [1.3, 0.9]}, cup2: {type: cup, on: sink_area, at: [1.35, 0.6], contents: {particles: 0, radius: 0.003}}}
  task: {choice: [{tree: pour, with: {source: cup1, target: cup2}}]}
  task.with.amount: {choice: [0.25, 0.5, 1.0]}
  expect: {choice: [{status: success, amount: {within: 0.05, or_beads: 2}, spilled: {max: 0.02}}]}
  objects.cup1.at: {on_surface: {surface: sink_area, margin: 0.12, reach: 0.40}}
  objects.cup2.at: {on_surface: {surface: sink_area, margin: 0.12, reach: 0.40}}
constraints: {min_distance: 0.25}
