"""Running a scenario: load and check it, build the world, compile the task's tree, tick it
in simulated time, measure the outcome, write the report (and the video)."""

from __future__ import annotations

import contextlib
import json
import signal
import sys
import time
import traceback
from collections.abc import Callable
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any


from cutpour.files import arguments
from cutpour.running.clearance import ClearanceMonitor
from cutpour.context import RunContext
from cutpour.errors import CutpourError, InputError
from cutpour.running.interrupts import Interrupted, StopRequests
from cutpour.running.report import Report, TraceFile, TreeShape, check_expect, clearance_report, count_retries, failures_from_trace, thinking_report, with_asked
from cutpour.running.runner import tick_tree
from cutpour.files.scenario import LoadedScenario, load_scenario

__all__ = ["RunOptions", "RunCrashed", "RunInterrupted", "run_scenario", "run_folder", "RUN_FILES", "TICK_SECONDS"]

TICK_SECONDS = 1.0 / 30.0


@dataclass
class RunOptions:
    seed: int | None = None
    gui: bool = False
    record: Path | None = None
    record_here: bool = False  # record to video.webm in the run's folder
    out: Path | None = None
    max_seconds: float = 600.0
    object_dirs: tuple[str, ...] = ()
    live: Callable[[str], None] | None = None
    trace: bool = True  # write trace.jsonl and states.npz beside report.json (a sweep: only with --keep)
    view: bool = True  # write view.html, the run's page, beside them (needs the trace)

    def __post_init__(self) -> None:  # the Python API refuses what the command line refuses
        if self.seed is not None:
            arguments.seed(self.seed)
        self.max_seconds = arguments.seconds(self.max_seconds)


class RunCrashed(CutpourError):
    """An unexpected exception inside a node or the world: a bug, not the user's input and
    not the robot's failure. The run's report.json says status ``error``; the traceback is in
    ``error.txt`` beside it."""

    def __init__(self, report: Report, error_file: Path, where: str, message: str, culprit: str = "cutpour"):
        super().__init__(f"internal error in {where}: {message}")
        self.report, self.error_file, self.where, self.culprit = report, error_file, where, culprit


#: The files a run writes in its folder: a new run removes these (and nothing else) first, so
#: that the folder holds only its last run's files, whatever that run got to write.
RUN_FILES = ("report.json", "trace.jsonl", "states.npz", "tree.json", "view.html", "error.txt", "video.webm")


class RunInterrupted(Interrupted):
    """A run stopped by SIGINT or SIGTERM: ``report`` says status ``interrupted`` with what it
    did so far, and its folder holds the report, the trace and the states so far."""


def run_folder(out: Path) -> Path:
    """``out`` made ready for a run: created, and emptied of an earlier run's files (only
    those). An InputError, before anything runs, when it cannot be a folder."""
    try:
        if out.exists() and not out.is_dir():
            raise InputError(f"--out {out}: a file of that name is in the way (a run writes a folder)")
        out.mkdir(parents=True, exist_ok=True)
    except OSError as error:
        raise InputError(f"--out {out}: cannot make this folder: {error.strerror}") from None
    for name in RUN_FILES:
        try:
            (out / name).unlink(missing_ok=True)
        except (IsADirectoryError, PermissionError) as error:
            raise InputError(f"{out / name}: cannot remove the earlier run's file: {error.strerror}") from None
    return out


def run_scenario(reference: str, options: RunOptions | None = None) -> tuple[Report, list[dict], LoadedScenario]:
    """Run one scenario; raises InputErrors when its files are wrong, RunCrashed on a bug,
    RunInterrupted when SIGINT or SIGTERM stopped it (cutpour.running.interrupts)."""
    options = options or RunOptions()
    started = time.perf_counter()
    renderer = None
    if options.record is not None or options.record_here:  # options, like files, are checked before anything runs
        from cutpour.world.camera import Renderer, check_video_path

        if options.record is not None:
            check_video_path(options.record)
        renderer = Renderer()
    loaded = load_scenario(reference, list(options.object_dirs))
    out = run_folder(options.out or Path("runs") / loaded.scenario.name)
    if options.record_here:
        options = replace(options, record=out / "video.webm")
    seed = loaded.scenario.seed if options.seed is None else options.seed
    session = _Session(loaded, options, seed, renderer, out)
    try:
        with StopRequests() as stop:
            report, trace = session.run(started, stop)
    except Interrupted as interrupt:  # a second Ctrl-C: at once, with what there is
        report, trace = session.interrupted(started, interrupt.signum), session.trace()
    except Exception as error:  # a bug: reported, never a traceback on the terminal
        where = getattr(error, "cutpour_node", None)
        report = Report(loaded.scenario.name, "error", seed, session.sim_time(), time.perf_counter() - started,
                        session.ticks(), 0, {"passed": False, "checks": []}, {"slices": [], "pours": []},
                        error={"node": where, "exception": type(error).__name__, "message": str(error)})
        session.close_trace()
        report.write(out, None if session.trace_file is not None else session.trace())
        error_file = out / "error.txt"
        error_file.write_text("".join(traceback.format_exception(error)))
        if options.trace:
            with contextlib.suppress(Exception):  # the page of a crashed run is a help; the crash is what is reported
                _write_tree_and_page(loaded, out, options, video=False)
        origins = {b.name: b.cutpour.origin for b in loaded.tree.root.iterate()}
        raise RunCrashed(report, error_file, f"node {where}" if where else "the world", str(error),
                         origins.get(where, "cutpour")) from None
    finally:
        session.close()
    session.close_trace()  # trace.jsonl, when the run keeps it, was written as it went
    report.write(out, None)
    if session.states is not None:
        session.states.write(out / "states.npz")
    if options.trace:
        _write_tree_and_page(loaded, out, options, video=options.record is not None)
    if session.stopped_by is not None:
        raise RunInterrupted(session.stopped_by, report)
    return report, trace, loaded


def _write_tree_and_page(loaded: LoadedScenario, out: Path, options: RunOptions, video: bool) -> None:
    from cutpour.language.render import outline

    (out / "tree.json").write_text(json.dumps(outline(loaded.tree)) + "\n")
    if options.view:
        from cutpour.faces.view import write_run_page

        write_run_page(out, video=options.record if video else None)


class _Session:
    """One run of a loaded scenario: the world, the fault injector, the recorder, the tick loop."""

    def __init__(self, loaded: LoadedScenario, options: RunOptions, seed: int, renderer: Any, out: Path):
        self.loaded, self.options, self.seed, self.renderer, self.out = loaded, options, seed, renderer, out
        self.world: Any = None
        self.recorder: Any = None
        self.injector: Any = None
        self.context: RunContext | None = None
        self.shape: TreeShape | None = None
        self.states: Any = None  # the StateRecorder, when the run keeps its files
        self.clearance: ClearanceMonitor | None = None
        self.trace_file: TraceFile | None = None  # trace.jsonl as the run goes, when it keeps its files
        self.runner_trace: list[dict] = []
        self.stopped_by: int | None = None  # the signal that stopped the run
        self.ticks_done = 0

    def sim_time(self) -> float:
        return float(self.world.time) if self.world is not None else 0.0

    def ticks(self) -> int:
        """The ticks that ran to their end."""
        return self.ticks_done

    def trace(self) -> list[dict]:
        return list(self.runner_trace)

    def run(self, started: float, stop: StopRequests) -> tuple[Report, list[dict]]:
        from cutpour.kinematics import RobotModel
        from cutpour.world.injector import FaultInjector, missing_objects
        from cutpour.world.interface import SimulatedRobot
        from cutpour.world.scene import World
        from cutpour.world.states import StateRecorder

        loaded, options, seed = self.loaded, self.options, self.seed
        scenario, tree = loaded.scenario, loaded.tree
        renderer = self.renderer
        if options.trace:
            self.trace_file = TraceFile(self.out / "trace.jsonl", self.runner_trace)
        world = self.world = World.build(scenario, loaded.kitchen, loaded.knowledge, gui=options.gui,
                                         show_robot=options.gui or options.record is not None,
                                         leave_out=missing_objects(scenario.faults),
                                         before_bodies=renderer.attach if renderer is not None else None)
        injector = self.injector = FaultInjector(world, scenario.faults, seed)
        if renderer is not None:
            from cutpour.world.camera import Recorder

            self.recorder = Recorder(world, options.record, renderer)
        shape = self.shape = TreeShape.of(tree.root)
        progress = _Progress(world, self.runner_trace, shape) if self.recorder is not None else None
        # the nodes see the world through the robot's senses and actuators, and plan with a
        # kinematic model of their own, which no fault can touch
        context = self.context = RunContext(world=SimulatedRobot(world), robot=RobotModel.pr2(),
                                            knowledge=loaded.knowledge, kitchen=loaded.kitchen, seed=seed)
        from cutpour.kinematics.collision import INFLUENCE_M, load_robot_geometry

        load_robot_geometry()
        monitor = self.clearance = ClearanceMonitor(context, world, INFLUENCE_M)
        self.states = StateRecorder(world, lambda: monitor.now) if options.trace else None
        context.on_start.append(injector.node_started)

        def on_tick(runner) -> None:
            self.ticks_done += 1
            injector.tick()
            monitor.measure()
            if self.states is not None:  # the world as this tick's nodes saw it
                self.states.record()
            if self.trace_file is not None:
                self.trace_file.flush()
            tip = runner.tip() if self.recorder is not None or options.live is not None else None
            if self.recorder is not None:
                self.recorder.caption.leaf = tip.name.rsplit("/", 1)[-1] if tip is not None else ""
                progress.caption(self.recorder.caption, context.clock())
                self.recorder.tick(context.clock())
            if options.live is not None:
                cuts = len(world.cuts)
                what = f"{tip.name.rsplit('/', 1)[-1]}: {tip.feedback_message}" if tip is not None else ""
                options.live(f"{context.clock():6.1f} s  slices {cuts:2d}  {what}"[:100])

        result = tick_tree(tree, context, tick_seconds=TICK_SECONDS, max_seconds=options.max_seconds,
                           on_tick=on_tick, trace=self.runner_trace, step=world.step, stop=stop)
        if result.stopped:
            return self.interrupted(started, stop.requested), result.trace
        status = {"SUCCESS": "success", "FAILURE": "failure"}.get(result.status.name, "timeout")
        return self._report(status, started, result.ticks, result.sim_time_s), result.trace

    def _report(self, status: str, started: float, ticks: int, sim_time_s: float,
                stopped_by: str | None = None) -> Report:
        """The report of the run as it stands: its outcome measured in the world now, every
        failure so far and what became of it, the checks of its expect block."""
        world, trace, scenario = self.world, self.runner_trace, self.loaded.scenario
        pours = with_asked(world.pour_outcomes(), trace)
        outcome = {
            "slices": [{"object": c.object, "slice": c.slice, "thickness_m": round(c.thickness_m, 5),
                        "sim_time_s": round(c.sim_time_s, 3)} for c in world.cuts],
            "pours": pours,
        }
        failures = failures_from_trace(trace, self.shape)
        retries = count_retries(self.loaded.tree.root)
        expect = check_expect(scenario.expect, status, outcome, retries, sim_time_s)
        return Report(scenario.name, status, self.seed, sim_time_s, time.perf_counter() - started, ticks,
                      retries, expect, outcome, failures, self.injector.struck + self.injector.not_struck(),
                      clearance=clearance_report(self.clearance.least, self.clearance.range_m),
                      stopped_by=stopped_by, thinking=thinking_report(self.context.thought, TICK_SECONDS))

    def interrupted(self, started: float, signum: int) -> Report:
        """The report of a run that ``signum`` stopped: status ``interrupted``, with the outcome
        and the failures so far (or, stopped before its world was built, none)."""
        self.stopped_by = signum
        name = signal.Signals(signum).name
        if self.context is None or self.shape is None or self.injector is None:
            return Report(self.loaded.scenario.name, "interrupted", self.seed, self.sim_time(),
                          time.perf_counter() - started, self.ticks(), 0, {"passed": False, "checks": []},
                          {"slices": [], "pours": []}, stopped_by=name)
        return self._report("interrupted", started, self.ticks(), self.sim_time(), stopped_by=name)

    def close_trace(self) -> None:
        if self.trace_file is not None:
            self.trace_file.close()

    def close(self) -> None:
        if self.recorder is not None:
            self.recorder.close()
            self.recorder = None
        if self.world is not None:
            self.world.close()
            self.world = None


class _Progress:
    """The outcome so far, as a video's caption says it: slices cut, how much of each
    container that held beads at the start has left it, and for ALERT_S after a leaf failed,
    what failed and why."""

    ALERT_S = 3.0

    def __init__(self, world: Any, trace: list[dict], shape: TreeShape):
        self.world, self.trace, self.shape = world, trace, shape
        self.start = {name: n for name, n in world.bead_counts.items() if n > 0}
        self.seen = 0  # trace events already looked at

    def text(self) -> str:
        parts = [f"slices {len(self.world.cuts)}"] if self.world.cuts else []
        for name, start in self.start.items():
            left = self.world.bead_counts.get(name, 0)
            parts.append(f"{name} {100 * (start - left) / start:.0f}% poured")
        return "   ".join(parts)

    def caption(self, caption: Any, now: float) -> None:
        caption.outcome = self.text()
        for event in self.trace[self.seen:]:  # a leaf's failure (not a condition's "no")
            node = event["node"]
            if event["status"] == "FAILURE" and not self.shape.children.get(node) and node not in self.shape.conditions:
                caption.alert = f"{self.shape.labels.get(node, node)} failed: {event.get('message', '')}"
                caption.alert_until = now + self.ALERT_S
        self.seen = len(self.trace)
        if now > caption.alert_until:
            caption.alert = ""


def live_printer() -> Callable[[str], None] | None:
    """A live status line on a terminal (nothing when output goes to a file or CI)."""
    if not sys.stderr.isatty():
        return None

    def show(line: str) -> None:
        sys.stderr.write("\r\033[K" + line)
        sys.stderr.flush()

    return show
