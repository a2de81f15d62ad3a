"""The collision model (Pinocchio + coal) agrees with PyBullet's closest points on the same
URDF: the PR2 parked in front of a counter, and moved into it."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pybullet
import pytest

from cutpour.kinematics.collision import CollisionModel, pr2_srdf_path
from cutpour.world.pr2 import load_pr2

HALF = np.array([0.45, 1.1, 0.45])  # the island's half extents (m)


def _pybullet_clearance(positions: np.ndarray, names: tuple, centre: np.ndarray) -> float:
    client = pybullet.connect(pybullet.DIRECT)
    try:
        body = load_pr2(client)
        body.set_joint_positions(names, positions)
        shape = pybullet.createCollisionShape(pybullet.GEOM_BOX, halfExtents=HALF.tolist(), physicsClientId=client)
        box = pybullet.createMultiBody(0, shape, -1, centre.tolist(), physicsClientId=client)
        return min(p[8] for p in pybullet.getClosestPoints(body.body, box, 1.0, physicsClientId=client))
    finally:
        pybullet.disconnect(client)


@pytest.mark.parametrize("gap_m", [0.045, 0.025, -0.015])
def test_clearance_to_a_counter_agrees_with_pybullet(pr2, gap_m: float) -> None:
    centre = np.array([0.83 - (0.045 - gap_m), 0.0, 0.45])  # the island ahead, moved closer
    model = CollisionModel(pr2)
    model.add_box("island", pin.SE3(np.eye(3), centre), HALF)
    parked = pr2.parked(pr2.neutral())
    found = model.clearance(parked)
    assert found.obstacle == "island" and found.link.startswith("base_link")
    assert found.distance_m == pytest.approx(_pybullet_clearance(parked, pr2.joint_names, centre), abs=0.002)
    assert (found.distance_m < 0) == (gap_m < 0)  # inside is negative, in both


def test_the_srdf_leaves_out_the_pairs_that_always_touch(pr2) -> None:
    assert pr2_srdf_path().is_file()
    model = CollisionModel(pr2, self_collisions=True)
    pairs = len(model.geometry.collisionPairs)
    every = model.links * (model.links - 1) // 2
    assert 0 < pairs < every  # the SRDF took its disabled pairs out
    parked = model.clearance(pr2.parked(pr2.neutral()))
    assert 0.05 < parked.distance_m < 0.5  # the parked arms are clear of the rest of the robot
