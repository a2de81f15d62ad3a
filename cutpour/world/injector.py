"""The fault injector: carries out a scenario's ``faults:`` on the world while the tree runs.

It watches which leaves start (the run context tells it, as a simulator would see the robot
start an action) and the simulated time, and when a fault strikes it changes the world: it
opens a gripper, makes a food resist the blade, locks an arm's joints, moves an object,
makes detection noisy. It never tells a node anything: the nodes find out from the world.
What struck, and when, goes into the report (``faults``).
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

from cutpour.files.faults import Missing, Moved, Noise, Slip, Tough, Unreachable

__all__ = ["FaultInjector", "FaultHooks", "missing_objects"]


class FaultHooks(Protocol):
    """What a fault may do to the world, and all it may do: the world implements these
    (cutpour.world.scene.World, "what faults do"), the injector calls only these."""

    time: float

    def seed_noise(self, seed: int) -> None:
        """Where the noise a fault adds starts: the same seed, the same noise."""

    def add_detection_noise(self, sigma_m: float, sigma_rad: float, objects: set[str]) -> None:
        """Detection sees ``objects`` (empty: all) off by this much (position m, yaw rad)."""

    def add_force_noise(self, sigma_n: float) -> None:
        """The wrist force sensors read with this much noise (N, standard deviation)."""

    def resist(self, food: str, times: int, short_m: float) -> None: ...

    def lock_arm(self, arm: str) -> None: ...

    def unlock_arm(self, arm: str) -> None: ...

    def displace(self, name: str, offset: np.ndarray) -> None: ...

    def holding(self, arm: str) -> str | None: ...

    def release(self, arm: str) -> str | None: ...

    def has_object(self, name: str) -> bool: ...

    def first_motion(self, key: str, since: float) -> float | None:
        """When the first motion named ``key`` (a leaf's path) commanded since ``since`` began."""


def missing_objects(faults: list) -> set[str]:
    """The objects a scenario lists that the ``missing`` faults leave out of the scene."""
    return {f.object for f in faults if isinstance(f, Missing)}


@dataclass
class _Pending:
    fault: Any
    due: float | None = None  # simulated time it strikes; None: waiting for its node's start
    node: Any = None  # the leaf whose start set it off (``lasts: node``)
    started: float = 0.0  # when that leaf started (s)


@dataclass
class FaultInjector:
    world: FaultHooks
    faults: list
    seed: int = 0
    struck: list[dict] = field(default_factory=list)
    _pending: list[_Pending] = field(default_factory=list)
    _starts: Counter = field(default_factory=Counter)
    _locked: list[tuple[Unreachable, Any]] = field(default_factory=list)  # (fault, its node or None: the run)

    def __post_init__(self) -> None:
        self.world.seed_noise(self.seed)
        for fault in self.faults:
            if isinstance(fault, Missing):
                self._record(fault, "not in the scene")
                continue
            at = getattr(fault, "at", None)
            if at is None:
                self._strike(_Pending(fault))
            else:
                self._pending.append(_Pending(fault, at.time_s))

    # -- what the run tells it -------------------------------------------------------------

    def node_started(self, leaf: Any) -> None:
        """A leaf starts (from INVALID or a finished state): count it by type. A fault at a
        leaf that moves strikes ``after_s`` after its first motion begins (the robot may think
        first, standing still); at one that does not, ``after_s`` after it starts."""
        kind = getattr(leaf, "NODE_TYPE", "")
        self._starts[kind] += 1
        for pending in self._pending:
            at = pending.fault.at
            if pending.due is None and pending.node is None and at.node == kind and self._starts[kind] == at.start:
                pending.node, pending.started = leaf, self.world.time
                if not getattr(leaf, "MOVES", False):
                    pending.due = self.world.time + at.after_s

    def tick(self) -> None:
        """Strike what is due; let a node-long lock go when its node has finished."""
        for pending in self._pending:
            if pending.due is None and pending.node is not None:
                began = self.world.first_motion(pending.node.name, pending.started)
                if began is not None:
                    pending.due = began + pending.fault.at.after_s
        for pending in list(self._pending):
            if pending.due is not None and self.world.time + 1e-9 >= pending.due and self._strike(pending):
                self._pending.remove(pending)
        for fault, node in list(self._locked):
            if node is not None and node.status.name != "RUNNING":
                self.world.unlock_arm(fault.arm)
                self._locked.remove((fault, node))
                self._record(fault, f"the {fault.arm} arm can move again")

    # -- striking -------------------------------------------------------------------------

    def _strike(self, pending: _Pending) -> bool:
        """Carry a fault out; False when it has to wait (a slip of an object not held yet)."""
        fault, world = pending.fault, self.world
        if isinstance(fault, Slip):
            arm = next((a for a in ("left", "right") if world.holding(a) == fault.object), None)
            if arm is None:
                return False
            world.release(arm)
            self._record(fault, f"dropped out of the {arm} gripper")
        elif isinstance(fault, Tough):
            world.resist(fault.object, fault.resists, fault.short_mm / 1000)
            self._record(fault, f"resists {fault.resists} plain slice(s), {fault.short_mm:.0f} mm above the board")
        elif isinstance(fault, Unreachable):
            world.lock_arm(fault.arm)
            node = pending.node if fault.lasts == "node" else None
            self._locked.append((fault, node))
            what = f"while {node.name} runs" if node is not None else "for the rest of the run"
            self._record(fault, f"the {fault.arm} arm is locked {what}")
        elif isinstance(fault, Moved):
            if not world.has_object(fault.object):
                self._record(fault, "nothing to move: it is not in the scene")
                return True
            world.displace(fault.object, np.array(fault.offset))
            self._record(fault, f"moved by {np.round(np.array(fault.offset) * 1000).astype(int).tolist()} mm")
        elif isinstance(fault, Noise):
            world.add_detection_noise(fault.sigma_m, float(np.radians(fault.sigma_deg)), set(fault.objects))
            world.add_force_noise(fault.force_n)
            self._record(fault, f"detection noise {fault.sigma_m * 1000:.1f} mm, {fault.sigma_deg:.1f} deg; "
                                f"wrist force noise {fault.force_n:.3f} N")
        return True

    def _record(self, fault: Any, what: str) -> None:
        entry = {"kind": fault.kind, "sim_time_s": round(self.world.time, 3), "what": what}
        for key in ("object", "arm"):
            if hasattr(fault, key):
                entry[key] = getattr(fault, key)
        self.struck.append(entry)

    def not_struck(self) -> list[dict]:
        """Faults whose moment never came (their node never started often enough)."""
        return [{"kind": p.fault.kind, "what": "never struck"} for p in self._pending]
