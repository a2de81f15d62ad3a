"""Where a target out of reach is put nearer an edge (nodes/rearranging.py): spots straight in
from it, slid along the edge when something is in the way, never near another object."""

from __future__ import annotations

from types import SimpleNamespace

import numpy as np
import pinocchio as pin
import pytest

from cutpour.context import RunContext
from cutpour.kinematics import RobotModel
from cutpour.scenario import load_scenario
from cutpour.scene_checks import footprint_outline
from cutpour.world.interface import SimulatedRobot
from cutpour.world.scene import World
from cutpour.nodes.rearranging import NEARER_CLEAR_M, NEARER_IN_M, moved_to, nearer_spots

ISLAND_NEAR_EDGE, ISLAND_FAR_EDGE = -0.68, -1.58
FACING_BOTH_LONG_EDGES = [np.array([-0.3, 1.0, np.pi]), np.array([-1.95, 1.0, 0.0])]


@pytest.fixture(scope="module")
def robot() -> RobotModel:
    return RobotModel.pr2()


def _leaf(robot: RobotModel, cup1_at: tuple[float, float]):
    loaded = load_scenario("pour_target_far_in")
    objects = dict(loaded.scenario.objects)
    objects["cup1"] = objects["cup1"].model_copy(update={"at": list(cup1_at)})
    scenario = loaded.scenario.model_copy(update={"objects": objects})
    world = World.build(scenario, loaded.kitchen, loaded.knowledge)
    context = RunContext(world=SimulatedRobot(world), robot=robot, knowledge=loaded.knowledge, kitchen=loaded.kitchen)
    return SimpleNamespace(context=context), world


def _clear(leaf, spot: np.ndarray) -> float:
    senses = leaf.context.world
    cup2 = footprint_outline(senses.perceive("cup2").knowledge, tuple(spot[:2]), np.eye(3))
    there = senses.detect("cup1")
    return cup2.distance(footprint_outline(senses.perceive("cup1").knowledge, tuple(there.translation[:2]), there.rotation))


def test_spots_are_straight_in_from_each_edge_the_robot_can_stand_at_the_nearest_first(robot) -> None:
    leaf, world = _leaf(robot, (-0.85, 0.6))
    try:
        spots = nearer_spots(leaf, "cup2", FACING_BOTH_LONG_EDGES)
        first = spots[0]
        # cup2 at x -1.10: 0.42 m from the near edge, 0.48 from the far one
        assert first[0] == pytest.approx(ISLAND_NEAR_EDGE - NEARER_IN_M, abs=1e-3) and first[1] == pytest.approx(1.0, abs=1e-3)
        assert any(s[0] == pytest.approx(ISLAND_FAR_EDGE + NEARER_IN_M, abs=1e-3) for s in spots)
        assert all(_clear(leaf, s) >= NEARER_CLEAR_M for s in spots)
        # only edges a base can face: none from the island's ends
        assert nearer_spots(leaf, "cup2", FACING_BOTH_LONG_EDGES[:1])[0][1] == pytest.approx(1.0, abs=1e-3)
        assert all(s[0] == pytest.approx(ISLAND_NEAR_EDGE - NEARER_IN_M, abs=1e-3)
                   for s in nearer_spots(leaf, "cup2", FACING_BOTH_LONG_EDGES[:1]))
    finally:
        world.close()


def test_a_spot_taken_by_another_object_is_slid_along_the_edge(robot) -> None:
    leaf, world = _leaf(robot, (ISLAND_NEAR_EDGE - NEARER_IN_M, 1.0))  # cup1 where cup2 would go
    try:
        spots = nearer_spots(leaf, "cup2", FACING_BOTH_LONG_EDGES[:1])
        assert spots and all(abs(s[1] - 1.0) > 0.1 for s in spots)
        assert all(_clear(leaf, s) >= NEARER_CLEAR_M for s in spots)
    finally:
        world.close()


def test_within_moved_to_the_robot_sees_the_object_there_and_nothing_else_moves(robot) -> None:
    leaf, world = _leaf(robot, (-0.85, 0.6))
    try:
        senses = leaf.context.world
        cup1 = senses.detect("cup1").translation.copy()
        elsewhere = pin.SE3(np.eye(3), np.array([-0.9, 1.3, 0.945]))
        with moved_to(leaf, "cup2", elsewhere):
            assert np.allclose(leaf.context.world.detect("cup2").translation, elsewhere.translation)
            assert np.allclose(leaf.context.world.detect("cup1").translation, cup1)
        assert leaf.context.world is senses
        assert not np.allclose(senses.detect("cup2").translation, elsewhere.translation)
    finally:
        world.close()
