"""A planning state written down and read back, exactly: what a leaf's planner reads when the
leaf starts in a run (the senses, the robot's memory, the tool frames its model was given, the
leaf's parameters as it read them), as JSON, so that the same planning is done again in a test
with no simulator (tests/states/ holds such records, tests/planning_states.py reads them).

Numbers are written as Python writes floats (``repr``: read back to the same bits), poses as
4x4 matrices, so a planner given the record plans what it planned in the run.
"""

from __future__ import annotations

import dataclasses
from typing import TYPE_CHECKING, Any

import numpy as np
import pinocchio as pin

from cutpour.plans import BeadCounts, PourPlan, SlicePlan, Stand

from .state import HeldThing, Memory, PlanningState, SeenObject, Snapshot

if TYPE_CHECKING:
    from cutpour.files.knowledge import ObjectKnowledge
    from cutpour.files.scenario import Kitchen
    from cutpour.kinematics import RobotModel

__all__ = ["record_state", "restore_state", "encode", "decode"]

_ARMS = ("left", "right")


def encode(value: Any) -> Any:
    """``value`` as JSON: poses, arrays and the typed plans tagged by what they are."""
    if isinstance(value, pin.SE3):
        return {"se3": value.homogeneous.tolist()}
    if isinstance(value, np.ndarray):
        return {"array": value.tolist()}
    if isinstance(value, (SlicePlan, PourPlan, Stand)):
        return {type(value).__name__: {f.name: encode(getattr(value, f.name)) for f in dataclasses.fields(value)}}
    if isinstance(value, BeadCounts):
        return {"BeadCounts": dataclasses.asdict(value)}
    if isinstance(value, dict):
        return {"dict": {k: encode(v) for k, v in value.items()}}
    if isinstance(value, (list, tuple)):
        return [encode(v) for v in value]
    if isinstance(value, np.generic):
        return value.item()
    return value


def decode(value: Any) -> Any:
    """What :func:`encode` wrote, read back."""
    if isinstance(value, list):
        return [decode(v) for v in value]
    if not isinstance(value, dict):
        return value
    (kind, data), = value.items()
    if kind == "se3":
        return pin.SE3(np.array(data, dtype=float))
    if kind == "array":
        return np.array(data, dtype=float)
    if kind == "dict":
        return {k: decode(v) for k, v in data.items()}
    if kind == "BeadCounts":
        return BeadCounts(**data)
    plan = {"SlicePlan": SlicePlan, "PourPlan": PourPlan, "Stand": Stand}[kind]
    return plan(**{k: decode(v) for k, v in data.items()})


def record_state(state: PlanningState, params: dict[str, Any]) -> dict[str, Any]:
    """What a planner may read of ``state``, and the leaf's ``params`` as it read them."""
    senses = state.senses
    objects = {}
    for name in senses.visible():
        seen = senses.perceive(name)
        objects[name] = {"type": seen.type, "half": encode(seen.half), "pose": encode(senses.detect(name)),
                         "beads": senses.beads_seen(name) if seen.knowledge.shape.container is not None else 0}
    memory = state.memory
    return {
        "base": encode(senses.base), "joints": encode(senses.joint_positions()),
        "objects": objects,
        "held": {arm: senses.holding(arm) for arm in _ARMS if senses.holding(arm) is not None},
        "openings": {arm: senses.gripper_opening(arm) for arm in _ARMS},
        "grasps": {arm: {"name": g.name, "in_gripper": encode(g.in_gripper),
                         "half": None if g.half is None else encode(g.half)} for arm, g in memory.grasps.items()},
        "memory": {"picked_from": encode(memory.picked_from), "picked_at": encode(memory.picked_at),
                   "let_go": memory.let_go, "tipped_deg": memory.tipped_deg, "tip_stopped": memory.tip_stopped,
                   "tilted_from": encode(memory.tilted_from)},
        "tool_frames": {name: [parent, encode(offset)] for name, (parent, offset) in state.robot.tool_frames.items()},
        "params": encode(params),
    }


def restore_state(record: dict[str, Any], robot: RobotModel, knowledge: dict[str, ObjectKnowledge],
                  kitchen: Kitchen | None) -> tuple[PlanningState, dict[str, Any]]:
    """The planning state :func:`record_state` wrote (``robot`` given its tool frames), and the
    leaf's parameters."""
    from cutpour.robot_interface import Seen

    for name, (parent, offset) in record["tool_frames"].items():
        robot.add_tool_frame(name, parent, decode(offset))
    objects = {name: SeenObject(Seen(name, knowledge[o["type"]], decode(o["half"])), decode(o["pose"]))
               for name, o in record["objects"].items()}
    snapshot = Snapshot(decode(record["base"]), decode(record["joints"]), objects, dict(record["held"]),
                        dict(record["openings"]), {name: o["beads"] for name, o in record["objects"].items()})
    grasps = {arm: HeldThing(g["name"], decode(g["in_gripper"]), None if g["half"] is None else decode(g["half"]))
              for arm, g in record["grasps"].items()}
    kept = record["memory"]
    memory = Memory(grasps=grasps, picked_from=decode(kept["picked_from"]), picked_at=decode(kept["picked_at"]),
                    let_go=dict(kept["let_go"]), tipped_deg=dict(kept["tipped_deg"]),
                    tip_stopped=dict(kept["tip_stopped"]), tilted_from=decode(kept["tilted_from"]))
    return PlanningState(robot, snapshot, memory, kitchen), decode(record["params"])
