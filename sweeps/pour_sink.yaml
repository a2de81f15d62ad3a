name: pour_sink
doc: >
  A full cup poured into an empty one, each anywhere on the sink area (the basin left out) that is 0.12 m from its
  edges and within 0.40 m of an edge the robot could stand at, at least 0.25 m apart; the
  robot where pour_sink puts it. A case succeeds when at least 90% of the beads arrive and at
  most 5% are spilled. A baseline that the issues after this one are judged on (docs/sweeps.md).
scenario: pour_sink
cases: 200
seed: 7
vary:
  objects:
    choice:
      - {cup1: {type: cup, on: sink_area, at: [1.3, 0.9]}, cup2: {type: cup, on: sink_area, at: [1.35, 0.6], contents: {particles: 0, radius: 0.003}}}
  task: {choice: [{tree: pour, with: {source: cup1, target: cup2}}]}
  expect: {choice: [{status: success, poured: {min: 0.9}, spilled: {max: 0.05}}]}
  objects.cup1.at: {on_surface: {surface: sink_area, margin: 0.12, reach: 0.40}}
  objects.cup2.at: {on_surface: {surface: sink_area, margin: 0.12, reach: 0.40}}
constraints: {min_distance: 0.25}
