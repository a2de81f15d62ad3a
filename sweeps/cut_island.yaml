name: cut_island
doc: >
  A loaf of bread or a weisswurst (chosen per case) and its knife, each anywhere on the kitchen
  island that is 0.12 m from its edges and within 0.40 m of an edge the robot could stand at,
  turned any way, at least 0.25 m apart; the robot where bread_island puts it. A case succeeds
  when the food is cut into at least two slices of 16 to 24 mm. The baseline that the issues
  after this one are judged on (docs/sweeps.md).
scenario: bread_island
cases: 200
seed: 7
vary:
  objects:
    choice:
      - {food: {type: bread, on: island, at: [-0.95, 0.85]}, knife: {type: big_knife, on: island, at: [-0.85, 1.25]}}
      - {food: {type: weisswurst, on: island, at: [-0.95, 0.85]}, knife: {type: knife, on: island, at: [-0.85, 1.25]}}
  task: {choice: [{tree: cut, with: {object: food}}]}
  expect: {choice: [{status: success, slices: {min: 2}, thickness_mm: {min: 16, max: 24}}]}
  objects.food.at: {on_surface: {surface: island, margin: 0.12, reach: 0.40}}
  objects.food.yaw_deg: {uniform: [0, 360]}
  objects.knife.at: {on_surface: {surface: island, margin: 0.12, reach: 0.40}}
  objects.knife.yaw_deg: {uniform: [0, 360]}
constraints: {min_distance: 0.25}
