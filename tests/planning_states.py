"""A leaf planned again from a state a run recorded (tests/states/, written by
tests/states/capture.py): its first motion, on the robot's planning state as the run had it,
with no simulator; the way the arm planner found for it."""

from __future__ import annotations

import json
from pathlib import Path

from cutpour.context import RunContext
from cutpour.files.scenario import load_scenario
from cutpour.kinematics import RobotModel
from cutpour.nodes import BUILTIN_LEAVES
from cutpour.planning.record import restore_state

STATES = Path(__file__).parent / "states"
LEAVES = {cls.NODE_TYPE: cls for cls in BUILTIN_LEAVES}


def first_motion(name: str) -> tuple[str, str, object]:
    """The first motion of the leaf recorded in ``tests/states/<name>.json`` (its scenario
    beside it), planned again: what it is, the way it went, and the leaf (its trajectory
    checked for collisions, as the run checks one)."""
    record = json.loads((STATES / f"{name}.json").read_text())
    loaded = load_scenario(str(STATES / record["scenario"]))
    state, params = restore_state(record, RobotModel.pr2(), loaded.knowledge, loaded.kitchen)
    leaf = LEAVES[record["type"]](record["node"], params)
    leaf.setup(context=RunContext(world=state.senses, robot=state.robot, knowledge=loaded.knowledge,
                                  kitchen=loaded.kitchen, memory=state.memory))
    leaf.initialise()
    assert not leaf.failure, leaf.failure
    segment = leaf.queue[0]
    trajectory = segment.plan(state.joint_positions())
    _, check, _, way = leaf._checks[id(trajectory)]
    assert check.collision is None
    return segment.what, way, leaf
