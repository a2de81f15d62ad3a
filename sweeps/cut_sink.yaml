name: cut_sink
doc: >
  A loaf of bread or a weisswurst (chosen per case) and its knife, each anywhere on the sink
  area (the basin left out) that is 0.12 m from its edges and within 0.40 m of an edge the
  robot could stand at, turned any way, at least 0.25 m apart; the robot where bread_sink puts
  it. A case succeeds when the food is cut into at least two slices of 16 to 24 mm. A baseline
  that the issues after this one are judged on (docs/sweeps.md).
scenario: bread_sink
cases: 200
seed: 7
vary:
  objects:
    choice:
      - {food: {type: bread, on: sink_area, at: [1.38, 0.65]}, knife: {type: big_knife, on: sink_area, at: [1.28, 0.25]}}
      - {food: {type: weisswurst, on: sink_area, at: [1.38, 0.65]}, knife: {type: knife, on: sink_area, at: [1.28, 0.25]}}
  task: {choice: [{tree: cut, with: {object: food}}]}
  expect: {choice: [{status: success, slices: {min: 2}, thickness_mm: {min: 16, max: 24}}]}
  objects.food.at: {on_surface: {surface: sink_area, margin: 0.12, reach: 0.40}}
  objects.food.yaw_deg: {uniform: [0, 360]}
  objects.knife.at: {on_surface: {surface: sink_area, margin: 0.12, reach: 0.40}}
  objects.knife.yaw_deg: {uniform: [0, 360]}
constraints: {min_distance: 0.25}
