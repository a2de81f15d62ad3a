"""Where a target out of reach is put nearer an edge (cutpour.planning.spots): spots straight
in from it, slid along the edge when something is in the way, never near another object; and
the what-if of an object moved there. Planned on the scenario's state, with no simulator."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from cutpour.kinematics import RobotModel
from cutpour.planning.spots import NEARER_CLEAR_M, NEARER_IN_M, nearer_spots
from cutpour.planning.state import PlanningState, scenario_state
from cutpour.files.scenario import load_scenario
from cutpour.files.scene_checks import footprint_outline

ISLAND_NEAR_EDGE, ISLAND_FAR_EDGE = -0.68, -1.58
FACING_BOTH_LONG_EDGES = [np.array([-0.3, 1.0, np.pi]), np.array([-1.95, 1.0, 0.0])]


@pytest.fixture(scope="module")
def robot() -> RobotModel:
    return RobotModel.pr2()


def _state(robot: RobotModel, cup1_at: tuple[float, float]) -> PlanningState:
    loaded = load_scenario("pour_target_far_in")
    objects = dict(loaded.scenario.objects)
    objects["cup1"] = objects["cup1"].model_copy(update={"at": list(cup1_at)})
    scenario = loaded.scenario.model_copy(update={"objects": objects})
    return scenario_state(scenario, loaded.kitchen, loaded.knowledge, robot)


def _clear(state: PlanningState, spot: np.ndarray) -> float:
    senses = state.senses
    cup2 = footprint_outline(senses.perceive("cup2").knowledge, tuple(spot[:2]), np.eye(3))
    there = senses.detect("cup1")
    return cup2.distance(footprint_outline(senses.perceive("cup1").knowledge, tuple(there.translation[:2]), there.rotation))


def test_spots_are_straight_in_from_each_edge_the_robot_can_stand_at_the_nearest_first(robot) -> None:
    state = _state(robot, (-0.85, 0.6))
    spots = nearer_spots(state, "cup2", FACING_BOTH_LONG_EDGES)
    first = spots[0]
    # cup2 at x -1.10: 0.42 m from the near edge, 0.48 from the far one
    assert first[0] == pytest.approx(ISLAND_NEAR_EDGE - NEARER_IN_M, abs=1e-3) and first[1] == pytest.approx(1.0, abs=1e-3)
    assert any(s[0] == pytest.approx(ISLAND_FAR_EDGE + NEARER_IN_M, abs=1e-3) for s in spots)
    assert all(_clear(state, s) >= NEARER_CLEAR_M for s in spots)
    # only edges a base can face: none from the island's ends
    assert nearer_spots(state, "cup2", FACING_BOTH_LONG_EDGES[:1])[0][1] == pytest.approx(1.0, abs=1e-3)
    assert all(s[0] == pytest.approx(ISLAND_NEAR_EDGE - NEARER_IN_M, abs=1e-3)
               for s in nearer_spots(state, "cup2", FACING_BOTH_LONG_EDGES[:1]))


def test_a_spot_taken_by_another_object_is_slid_along_the_edge(robot) -> None:
    state = _state(robot, (ISLAND_NEAR_EDGE - NEARER_IN_M, 1.0))  # cup1 where cup2 would go
    spots = nearer_spots(state, "cup2", FACING_BOTH_LONG_EDGES[:1])
    assert spots and all(abs(s[1] - 1.0) > 0.1 for s in spots)
    assert all(_clear(state, s) >= NEARER_CLEAR_M for s in spots)


def test_with_an_object_moved_the_robot_sees_it_there_and_nothing_else_moves(robot) -> None:
    """A what-if is another state: the one it was made from, and so the running tree's senses,
    see the object where it is."""
    state = _state(robot, (-0.85, 0.6))
    cup1 = state.senses.detect("cup1").translation.copy()
    elsewhere = pin.SE3(np.eye(3), np.array([-0.9, 1.3, 0.945]))
    moved = state.with_object_moved("cup2", elsewhere)
    assert np.allclose(moved.senses.detect("cup2").translation, elsewhere.translation)
    assert np.allclose(moved.senses.detect("cup1").translation, cup1)
    assert not np.allclose(state.senses.detect("cup2").translation, elsewhere.translation)
    there = moved.standing_at(np.array([-0.3, 1.3, np.pi]))  # what-ifs compose
    assert np.allclose(there.senses.detect("cup2").translation, elsewhere.translation)
    assert np.allclose(there.base.translation, [-0.3, 1.3, 0.0]) and np.allclose(state.base.translation[:2], [-0.3, 0.9])
