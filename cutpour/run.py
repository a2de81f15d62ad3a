"""Running a scenario: load and check it, build the world, compile the task's tree, tick it
in simulated time, measure the outcome, write the report (and the video)."""

from __future__ import annotations

import sys
import time
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

from .context import RunContext
from .report import Report, check_expect, failures_from_trace
from .runner import tick_tree
from .scenario import LoadedScenario, load_scenario

__all__ = ["RunOptions", "run_scenario", "TICK_SECONDS"]

TICK_SECONDS = 1.0 / 30.0


@dataclass
class RunOptions:
    seed: int | None = None
    gui: bool = False
    record: Path | None = None
    out: Path | None = None
    max_seconds: float = 600.0
    object_dirs: tuple[str, ...] = ()
    live: Callable[[str], None] | None = None


def run_scenario(reference: str, options: RunOptions | None = None) -> tuple[Report, list[dict], LoadedScenario]:
    """Run one scenario; raises InputErrors when its files are wrong."""
    from .world.injector import FaultInjector, missing_objects
    from .world.scene import World

    options = options or RunOptions()
    started = time.perf_counter()
    loaded = load_scenario(reference, list(options.object_dirs))
    scenario = loaded.scenario
    seed = scenario.seed if options.seed is None else options.seed
    tree = loaded.tree
    world = World.build(scenario, loaded.kitchen, loaded.knowledge, gui=options.gui,
                        show_robot=options.gui or options.record is not None,
                        leave_out=missing_objects(scenario.faults))
    injector = FaultInjector(world, scenario.faults, seed)
    recorder = None
    if options.record is not None:
        from .world.camera import Recorder

        recorder = Recorder(world, options.record)
    context = RunContext(world=world, robot=world.kinematics, knowledge=loaded.knowledge)
    context.extras["seed"] = seed
    context.on_start.append(injector.node_started)

    def on_tick(runner) -> None:
        injector.tick()
        if recorder is not None:
            recorder.tick(context.clock())
        if options.live is not None:
            tip = runner.tip()
            cuts = len(world.cuts)
            what = f"{tip.name.rsplit('/', 1)[-1]}: {tip.feedback_message}" if tip is not None else ""
            options.live(f"{context.clock():6.1f} s  slices {cuts:2d}  {what}"[:100])

    try:
        result = tick_tree(tree, context, tick_seconds=TICK_SECONDS, max_seconds=options.max_seconds,
                           on_tick=on_tick)
        pours = [world.pour_outcome(s, t) for s, t in dict.fromkeys(world.pours)]
    finally:
        if recorder is not None:
            recorder.close()
        world.close()
    status = {"SUCCESS": "success", "FAILURE": "failure"}.get(result.status.name, "timeout")
    outcome = {
        "slices": [{"object": c.object, "slice": c.slice, "thickness_m": round(c.thickness_m, 5),
                    "sim_time_s": round(c.sim_time_s, 3)} for c in world.cuts],
        "pours": pours,
    }
    behaviours = list(tree.root.iterate())
    failures = failures_from_trace(result.trace, {b.name: b.cutpour.type for b in behaviours},
                                   {b.name for b in behaviours if not getattr(b, "children", [])},
                                   {b.name for b in behaviours if getattr(b, "CONDITION", False)})
    retries = sum(1 for f in failures if f["recovered_by"] is not None)
    expect = check_expect(scenario.expect, status, outcome, retries, result.sim_time_s)
    report = Report(scenario.name, status, seed, result.sim_time_s, time.perf_counter() - started, result.ticks,
                    retries, expect, outcome, failures, injector.struck + injector.not_struck())
    out = options.out or Path("runs") / scenario.name
    report.write(out, result.trace)
    return report, result.trace, loaded


def live_printer() -> Callable[[str], None] | None:
    """A live status line on a terminal (nothing when output goes to a file or CI)."""
    if not sys.stderr.isatty():
        return None

    def show(line: str) -> None:
        sys.stderr.write("\r\033[K" + line)
        sys.stderr.flush()

    return show
