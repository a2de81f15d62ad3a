#!/usr/bin/env python3
"""Scenario benchmark: each scenario's wall time against its physics floor, and where the rest
goes. Measured, never asserted.

    python benchmarks/scenarios.py [--repeat 3] [--profile] [--json FILE] [NAME ...]

A scenario runs as ``bt-run NAME --no-view`` does (its trace written, no page, no video), in
this process; its wall time is counted from the end of its scene's build to the end of the
run (the imports and the build left out). Its floor is the same scene built again and stepped
through the same simulated time with no tree and no planning: every call the run made to the
world that changes it (a motion started or stopped, a drive, a grasp, a release, a fault, each
tick's step) made again at the same simulated time, so the arms move as they did, the beads
pour and the knife cuts as they did. The benchmark checks that the floor ends where the run
ended (every object at the same pose, the same beads in each container) and says so. Run and
floor alternate ``--repeat`` times; the least of each is kept (the machine's other work only
ever adds).

With ``--profile`` a further run of each is profiled (its planners' threads too) and its own
time (a function's, without what it calls) is put in the rooms it was spent in: the physics,
IK, collision checks, the base planner, the other planning, the tree and its leaves, writing
files, and the rest.

It runs against any cutpour that has ``World`` in cutpour.world.scene, so the same file times
an older commit side by side: ``path/to/old/.venv/bin/python benchmarks/scenarios.py``.
"""

from __future__ import annotations

import argparse
import copy
import cProfile
import json
import pstats
import tempfile
import threading
import time
from collections import Counter
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]

#: The World's methods that change it: a run's calls to them are its world's whole history.
CHANGES_THE_WORLD = ("execute", "stop", "drive", "attach", "grasp", "release", "set_gripper", "displace",
                     "resist", "lock_arm", "unlock_arm", "seed_noise", "add_detection_noise", "add_force_noise",
                     "step")


def _run_scenario() -> Any:
    try:
        from cutpour.running.scenario_run import RunOptions, run_scenario
    except ImportError:  # an older layout
        from cutpour.scenario_run import RunOptions, run_scenario
    return RunOptions, run_scenario


class WorldTape:
    """Records, while installed, how each World was built and every call that changed it,
    with the time the build ended (a run's clock starts there)."""

    def __init__(self) -> None:
        from cutpour.world.scene import World

        self.world_class = World
        self.built: tuple | None = None
        self.built_at = 0.0
        self.calls: list[tuple[str, tuple, dict]] = []
        self.ended: dict | None = None  # the run's world as it closed
        self._originals: dict[str, Any] = {}

    def install(self) -> None:
        World, tape = self.world_class, self
        build = World.build.__func__
        self._originals["build"] = World.build

        def recorded_build(cls, *args, **kwargs):  # noqa: ANN001, ANN202
            world = build(cls, *args, **kwargs)
            tape.built = (args, {k: v for k, v in kwargs.items() if k != "before_bodies"})
            tape.calls = []
            tape.built_at = time.perf_counter()
            return world

        World.build = classmethod(recorded_build)
        for name in CHANGES_THE_WORLD:
            original = getattr(World, name, None)
            if original is None:  # not in an older World
                continue
            self._originals[name] = original

            def recorded(world, *args, _name=name, _original=original, **kwargs):  # noqa: ANN001, ANN202
                if not getattr(world, "_replaying", False):
                    tape.calls.append((_name, copy.deepcopy(args), copy.deepcopy(kwargs)))
                return _original(world, *args, **kwargs)

            setattr(World, name, recorded)
        close = self._originals["close"] = World.close

        def closing(world):  # noqa: ANN001, ANN202
            if not getattr(world, "_replaying", False):
                tape.ended = world_state(world)
            return close(world)

        World.close = closing

    def uninstall(self) -> None:
        for name, original in self._originals.items():
            setattr(self.world_class, name, original)


def world_state(world: Any) -> dict:
    """Where every object is and how many beads each container holds: what a floor must end at."""
    import pybullet

    poses = {}
    for name, thing in world.objects.items():
        position, orientation = pybullet.getBasePositionAndOrientation(thing.body, physicsClientId=world.client)
        poses[name] = [*position, *orientation]
    beads = {name: world.beads_inside(name) for name, thing in world.objects.items()
             if getattr(thing.knowledge.shape, "container", None) is not None}
    return {"time": round(world.time, 9), "poses": poses, "beads": beads}


def floor(tape: WorldTape) -> tuple[float, dict]:
    """The physics alone: the scene of ``tape`` built again and every recorded call made again
    in order (the ticks' steps among them); its wall time after the build, and its end state."""
    args, kwargs = tape.built
    world = tape._originals["build"](*copy.deepcopy(args), **kwargs)
    world._replaying = True
    started = time.perf_counter()
    for name, call_args, call_kwargs in tape.calls:  # copied as they were made: the run changed none
        getattr(world, name)(*call_args, **call_kwargs)
    wall = time.perf_counter() - started
    state = world_state(world)
    world.close()
    return wall, state


def _same(a: dict, b: dict) -> bool:
    if a["time"] != b["time"] or a["beads"] != b["beads"] or a["poses"].keys() != b["poses"].keys():
        return False
    return all(np.allclose(a["poses"][k], b["poses"][k], atol=1e-9) for k in a["poses"])


#: Where a function's own time goes, by the path of its file (the first that matches).
ROOMS = (
    ("physics", ("pybullet", "/world/")),
    ("IK", ("kinematics/inverse", "kinematics/solve_ik", "kinematics/qp", "kinematics/frame_task", "qpsolvers",
            "daqp", "osqp")),
    ("collision checks", ("kinematics/collision", "coal")),
    ("base planner", ("kinematics/base_planner", "shapely")),
    ("other planning", ("/planning/", "/kinematics/", "pinocchio")),
    ("tree and leaves", ("py_trees", "/nodes/", "running/runner", "/faces/")),
    ("writing files", ("running/report", "trace", "states", "json", "numpy/lib/_npyio", "zipfile")),
)


def _room(where: str) -> str:
    for room, marks in ROOMS:
        if any(m in where for m in marks):
            return room
    return "rest"


def profiled(run: Any) -> dict[str, float]:
    """Run ``run()`` profiled in every thread it starts; its own time by room (s). A built-in
    function's time (a numpy call, a coal query) goes to the room of whoever called it; the
    time the tick's thread spends waiting for a planner is left out (the planner's own counts)."""
    profiles = [cProfile.Profile()]
    start_thread = threading.Thread.run

    def run_profiled(thread):  # noqa: ANN001, ANN202
        profile = cProfile.Profile()
        profiles.append(profile)
        profile.enable()
        try:
            return start_thread(thread)
        finally:
            profile.disable()

    threading.Thread.run = run_profiled
    profiles[0].enable()
    try:
        run()
    finally:
        profiles[0].disable()
        threading.Thread.run = start_thread
    stats = pstats.Stats(profiles[0])
    for profile in profiles[1:]:
        stats.add(profile)
    rooms: Counter = Counter()
    for (filename, _, name), (_, _, own, _, callers) in stats.stats.items():
        if filename != "~":
            rooms[_room(filename)] += own
            continue
        if "acquire" in name or "wait" in name:
            continue  # a thread waiting for another
        if "pybullet" in name:
            rooms["physics"] += own
            continue
        edges = sum(edge[2] for edge in callers.values()) or 1.0
        for (caller_file, _, _), edge in callers.items():
            rooms[_room(caller_file) if caller_file != "~" else "rest"] += own * edge[2] / edges
    return {room: round(seconds, 3) for room, seconds in rooms.most_common()}


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("names", nargs="*", help="scenario names (default: every scenario in scenarios/)")
    parser.add_argument("--repeat", type=int, default=3, help="runs and floors of each, alternating; the least kept")
    parser.add_argument("--profile", action="store_true", help="and where the time went, from a profiled run")
    parser.add_argument("--json", type=Path)
    args = parser.parse_args()
    RunOptions, run_scenario = _run_scenario()
    names = args.names or sorted(p.stem for p in (ROOT / "scenarios").glob("*.yaml"))
    tape = WorldTape()
    tape.install()
    rows = {}
    for name in names:
        runs, floors, report, matched = [], [], None, True
        for _ in range(max(args.repeat, 1)):
            with tempfile.TemporaryDirectory() as out:
                report, _, _ = run_scenario(name, RunOptions(out=Path(out), view=False))
                runs.append(time.perf_counter() - tape.built_at)
            wall, state = floor(tape)
            floors.append(wall)
            matched = matched and tape.ended is not None and _same(tape.ended, state)
        run_s, floor_s = min(runs), min(floors)
        rows[name] = {"status": report.status, "expect_passed": report.expect["passed"], "ticks": report.ticks,
                      "sim_time_s": round(report.sim_time_s, 2), "run_s": round(run_s, 3), "floor_s": round(floor_s, 3),
                      "ratio": round(run_s / floor_s, 2), "floor_matched": matched}
        if args.profile:
            with tempfile.TemporaryDirectory() as out:
                rows[name]["rooms_s"] = profiled(lambda: run_scenario(name, RunOptions(out=Path(out), view=False)))
        r = rows[name]
        print(f"{name}: {r['status']}, {r['sim_time_s']} s simulated; run {r['run_s']} s, floor {r['floor_s']} s, "
              f"{r['ratio']}x" + ("" if matched else " (the floor did NOT end where the run did)")
              + (f"; {r['rooms_s']}" if args.profile else ""), flush=True)
    tape.uninstall()
    print("\n| scenario | status | sim s | run s | floor s | ratio | floor matched |")
    print("|---|---|---|---|---|---|---|")
    for name, r in rows.items():
        print(f"| {name} | {r['status']} | {r['sim_time_s']} | {r['run_s']} | {r['floor_s']} | {r['ratio']}x | "
              f"{'yes' if r['floor_matched'] else 'NO'} |")
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(rows, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
