"""Shared fixtures: the kinematic models are built once per test session (about 50 ms each)."""

from __future__ import annotations

import numpy as np
import pytest

from cutpour.kinematics import PR2_ARM_JOINTS, RobotModel


@pytest.fixture(scope="session")
def pr2() -> RobotModel:
    """Torso and both arms, the other joints locked at 0."""
    return RobotModel.pr2()


@pytest.fixture(scope="session")
def right_arm() -> RobotModel:
    return RobotModel.pr2(joints=PR2_ARM_JOINTS["right"])


@pytest.fixture(scope="session")
def left_arm() -> RobotModel:
    return RobotModel.pr2(joints=PR2_ARM_JOINTS["left"])


@pytest.fixture
def rng() -> np.random.Generator:
    return np.random.default_rng(12345)
