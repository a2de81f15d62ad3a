"""A leaf planned again from the state a run recorded as it began (tests/states/, written by
tests/states/capture.py), on the robot's planning state as the run had it, with no
simulator: a motion leaf's first motions and the ways the arm planner found for them, a
resolver's answer, the base planner's way to a place."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import py_trees

from cutpour.context import RunContext
from cutpour.files.scenario import LoadedScenario, load_scenario
from cutpour.kinematics import RobotModel
from cutpour.nodes import BUILTIN_LEAVES
from cutpour.planning.record import restore_state
from cutpour.kinematics.base_planner import plan_base_path
from cutpour.planning.scene import allowance, planning_scene
from cutpour.planning.reach import held_pose
from cutpour.planning.state import PlanningState, SeenObject, here_pose
from cutpour.plans import Stand

STATES = Path(__file__).parent / "states"
LEAVES = {cls.NODE_TYPE: cls for cls in BUILTIN_LEAVES}


def _restored(record: dict) -> tuple[PlanningState, dict, LoadedScenario]:
    loaded = load_scenario(str(STATES / record["scenario"]))
    state, params = restore_state(record, RobotModel.pr2(), loaded.knowledge, loaded.kitchen)
    return state, params, loaded


def restored(name: str) -> tuple[PlanningState, dict, LoadedScenario]:
    """The planning state recorded in ``tests/states/<name>.json``, the leaf's parameters as it
    read them, and the scenario beside the record (its kitchen, its objects' knowledge)."""
    return _restored(json.loads((STATES / f"{name}.json").read_text()))


def _leaf(name: str) -> tuple[object, PlanningState]:
    """The leaf recorded in ``tests/states/<name>.json``, made with the parameters it read and
    set up on the state it began in, and that state."""
    record = json.loads((STATES / f"{name}.json").read_text())
    state, params, loaded = _restored(record)
    leaf = LEAVES[record["type"]](record["node"], params)
    leaf.setup(context=RunContext(world=state.senses, robot=state.robot, knowledge=loaded.knowledge,
                                  kitchen=loaded.kitchen, memory=state.memory))
    return leaf, state


def motions(name: str, count: int = 1) -> tuple[list[tuple[str, str]], object]:
    """The first ``count`` motions of the leaf recorded in ``tests/states/<name>.json`` (its
    scenario beside it), planned again one after another, each from where the one before it
    ends, the robot's joints there: what each is and the way it went, each checked for
    collisions as the run checks one; and the leaf. A release between them is acted out on the
    snapshot (the gripper opens, the object stays where the hand let it go); a grasp cannot
    be, with no world to close on."""
    leaf, state = _leaf(name)
    leaf.initialise()
    if leaf.queue is None:  # its segments made here at once, as a run makes them while it thinks
        leaf.call_off_thinking()
        leaf.queue = leaf.segments()
    assert not leaf.failure, leaf.failure
    went, positions = [], state.joint_positions()
    for segment in leaf.queue[:count]:
        if went and leaf.queue[len(went) - 1].then is not None:
            _let_go(state, leaf.queue[len(went) - 1])
        trajectory = segment.plan(positions)
        _, check, _, way = leaf._checks[id(trajectory)]
        assert check.collision is None
        went.append((segment.what, way))
        positions = state.senses.joints = trajectory.final
    return went, leaf


def _let_go(state: PlanningState, segment: object) -> None:
    """Run ``segment``'s ``then`` on the snapshot, which must be a release: each object a
    gripper stops holding is seen where the hand holds it now."""
    senses = state.senses
    held = {arm: (name, held_pose(state, arm)) for arm, name in senses.held.items()}
    segment.then()
    assert all(senses.held.get(arm) in (None, name) for arm, (name, _) in held.items()), "only a release acts here"
    for arm, (name, pose) in held.items():
        if senses.held.get(arm) is None:
            senses.objects = {**senses.objects, name: SeenObject(senses.objects[name].seen, pose)}


def first_motion(name: str) -> tuple[str, str, object]:
    """The first motion of a recorded leaf (:func:`motions`): what it is, its way, the leaf."""
    went, leaf = motions(name)
    (what, way), = went
    return what, way, leaf


def resolved(name: str) -> dict:
    """The resolver recorded in ``tests/states/<name>.json``, asked again (its ``resolve``): what
    it wrote, by output key (the blackboard emptied after, as every run empties it first)."""
    leaf, _ = _leaf(name)
    try:
        leaf.resolve()
        return {key: leaf.blackboard.get(leaf.output_path(key)) for key in leaf.OUTPUTS
                if leaf.blackboard.exists(leaf.output_path(key))}
    finally:
        py_trees.blackboard.Blackboard.clear()


def base_path_to(name: str, stand: Stand) -> list:
    """The way move_base plans to ``stand`` from the state recorded in ``tests/states/<name>.json``
    (MotionError saying why there is none)."""
    state, _, loaded = restored(name)
    scene, poses = planning_scene(state)
    floor = (*loaded.kitchen.floor.x, *loaded.kitchen.floor.y) if loaded.kitchen.floor is not None else None
    goal = np.array([*stand.xy, math.radians(stand.yaw_deg)])
    return plan_base_path(scene, state.joint_positions(), here_pose(state.senses), goal, floor,
                          allowance(state, poses))
