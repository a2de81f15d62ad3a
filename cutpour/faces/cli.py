"""The ``bt-run`` command line.

``bt-run SCENARIO`` (or ``bt-run run SCENARIO``) runs a scenario; ``validate`` checks files
and reports every problem with file:line:column; ``render`` draws a tree; ``nodes`` lists
the registered node types; ``schema`` prints the JSON Schema of each kind of file;
``robot`` solves and shows a PR2 reach. Exit codes: 0 success (or the expect block met),
1 the robot could not do it (or the expect block was not met), 2 the input was wrong, 3 an
internal error (a bug: one line on the terminal, the traceback in a file it names).
"""

from __future__ import annotations

import argparse
import math
import os
import signal
import sys
import time
from collections.abc import Sequence
from pathlib import Path

from cutpour import __version__
from cutpour.files import arguments
from cutpour.files.diagnostics import InputErrors
from cutpour.errors import InputError
from cutpour.running.interrupts import Interrupted, exit_code, terminate_as_interrupt

__all__ = ["main"]

#: ``--record`` without a file name: the run's folder's video.webm.
RECORD_HERE = Path("video.webm")


def _finite(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"expected a finite number, got {text!r}")
    return value


#: How far from the base (m, along any axis) a gripper target of ``bt-run robot`` may be: the
#: PR2 reaches about 1 m, so 10 m is no target but a typing mistake (1e308 would overflow the
#: solver's squares).
ROBOT_TARGET_MAX_M = 10.0
#: The largest angle ``--rpy-deg`` takes (deg): a few turns either way.
ROBOT_ANGLE_MAX_DEG = 1080.0


def _target_m(text: str) -> float:
    value = _finite(text)
    if abs(value) > ROBOT_TARGET_MAX_M:
        raise argparse.ArgumentTypeError(f"expected a position within {ROBOT_TARGET_MAX_M:g} m of the base, got {text!r}")
    return value


def _angle_deg(text: str) -> float:
    value = _finite(text)
    if abs(value) > ROBOT_ANGLE_MAX_DEG:
        raise argparse.ArgumentTypeError(f"expected an angle within {ROBOT_ANGLE_MAX_DEG:g} deg, got {text!r}")
    return value


def _checked(check):
    """An argparse type from one of cutpour.files.arguments' checks, which the Python API shares."""

    def parse(text: str):
        try:
            value = int(text)
        except ValueError:
            raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
        try:
            return check(value)
        except arguments.BadArgument as error:
            raise argparse.ArgumentTypeError(error.problem) from None

    parse.__name__ = check.__name__
    return parse


_seed = _checked(arguments.seed)
_cases = _checked(arguments.case_count)
_workers = _checked(arguments.worker_count)


def _positive(text: str) -> float:
    value = _finite(text)
    if value <= 0:
        raise argparse.ArgumentTypeError(f"expected a number above 0, got {text!r}")
    return value


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(
        prog="bt-run",
        description="cutpour: YAML behaviour trees for a simulated PR2 that cuts and pours.",
    )
    parser.add_argument("--version", action="version", version=f"cutpour {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND")

    run = commands.add_parser(
        "run", help="run a scenario (also: bt-run SCENARIO)",
        description="Run a scenario headless: build the kitchen, tick the task's tree in simulated time, "
        "report what happened. Exit 0 when the expect block is met, 1 when not, 2 for invalid input, "
        "3 for an internal error (report.json says status error; the traceback is in error.txt beside it).",
    )
    run.add_argument("scenario", metavar="SCENARIO", help="a scenario file, or a built-in name (bread_island)")
    run.add_argument("--gui", action="store_true", help="open PyBullet's window")
    run.add_argument("--record", type=Path, nargs="?", const=RECORD_HERE, metavar="FILE",
                     help="record a video: FILE (.webm, .mp4 or .gif), or without FILE video.webm in the run's folder; "
                     "1280x720, 15 frames per simulated second, the page plays it")
    run.add_argument("--no-view", action="store_true", help="do not write view.html, the run's page")
    run.add_argument("--seed", type=_seed, help="override the scenario's seed (0 or more)")
    run.add_argument("--out", type=Path, metavar="DIR", help="where report.json and trace.jsonl go "
                     "(default runs/<scenario>/)")
    run.add_argument("--objects", action="append", default=[], metavar="DIR", help="extra object knowledge folder")
    run.add_argument("--no-expect", action="store_true", help="exit 0 when the task succeeded, 1 when it failed")
    run.add_argument("--max-seconds", type=_positive, default=600.0, help="simulated time budget (s)")

    robot = commands.add_parser(
        "robot",
        help="solve where the PR2's torso and arm must be for a gripper pose, and show it",
        description="Solve full 6D IK for one gripper (torso and that arm move, the other arm stays) "
        "and print the joint positions, the remaining error and the time it took.",
    )
    robot.add_argument("--arm", choices=["left", "right"], default="right")
    robot.add_argument(
        "--xyz", nargs=3, type=_target_m, metavar=("X", "Y", "Z"), required=True,
        help="gripper position in the robot's base frame (m): x forward, y left, z up from the floor",
    )
    robot.add_argument(
        "--rpy-deg", nargs=3, type=_angle_deg, metavar=("ROLL", "PITCH", "YAW"), default=(0.0, 0.0, 0.0),
        help="gripper orientation (degrees, fixed axes x-y-z); 0 0 0 points the fingers forward",
    )
    robot.add_argument("--torso", type=_finite, default=None, help="lock the torso at this height (m)")

    validate = commands.add_parser(
        "validate", help="check trees, objects, scenarios, kitchens and sweeps, reporting every problem",
        description="Check files, told apart by their top-level keys; a scenario with every file it pulls in, "
        "with exactly the checks of a run. Every problem is reported with file:line:column; the exit code is 2 "
        "if there is any.",
    )
    validate.add_argument("paths", nargs="+", metavar="PATH",
                          help="files, folders to search for *.yaml, or built-in scenario names (bread_island)")
    validate.add_argument("--trees", action="append", default=[], metavar="DIR", help="extra tree folder")
    validate.add_argument("--objects", action="append", default=[], metavar="DIR",
                          help="extra object knowledge folder (as for a run)")

    render = commands.add_parser("render", help="draw a tree with its parameters")
    render.add_argument("tree", metavar="TREE", help="a tree name (cut, pour, ...) or a path to a .yaml file")
    render.add_argument("--format", choices=["unicode", "ascii", "dot", "mermaid"], default="unicode")
    render.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                        help="bind a tree parameter (VALUE is read as YAML)")
    render.add_argument("--no-params", action="store_true", help="node names only")
    render.add_argument("--trees", action="append", default=[], metavar="DIR", help="extra tree folder")

    sweep = commands.add_parser(
        "sweep", help="run a scenario's varied cases (locally or on Ray) and measure how often its expect is met",
        description="Draw a sweep's cases (same seed, same cases), run them on a local process pool or on Ray, "
        "append each result to runs/sweeps/<name>/cases.jsonl as it finishes, and summarise: the success rate with "
        "its 95%% interval, failures grouped by reason, outcomes, the rate per varied value. Exit 0 when the "
        "sweep's expect holds, 1 when not, 2 for invalid input.")
    sweep.add_argument("sweep", metavar="SWEEP", help="a sweep file, or a built-in sweep's name")
    sweep.add_argument("--workers", type=_workers, help="cases at once (default: the number of cores)")
    sweep.add_argument("--ray", nargs="?", const=True, default=None, metavar="ADDRESS",
                       help="run on Ray: a local cluster, or the cluster at ADDRESS")
    sweep.add_argument("--resume", action="store_true", help="skip the cases already in cases.jsonl")
    sweep.add_argument("--cases", type=_cases, help="run this many cases instead of the file's")
    sweep.add_argument("--seed", type=_seed, help="draw the cases with this seed instead of the file's (results in "
                       "runs/sweeps/<name>_seed<N>/ unless --out says where)")
    sweep.add_argument("--dry-run", action="store_true", help="print the cases that would run, run none")
    sweep.add_argument("--keep", action="store_true", help="keep each case's trace as well as its report")
    sweep.add_argument("--out", type=Path, metavar="DIR", help="where the results go (default runs/sweeps/<name>/)")
    sweep.add_argument("--no-view", action="store_true", help="do not write view.html, the sweep's page")

    view = commands.add_parser(
        "view", help="write the page of a run or a sweep (view.html) from its folder",
        description="Write view.html in a run's folder (from report.json, trace.jsonl, tree.json, states.npz and "
        "the video beside them) or a sweep's (from summary.json, cases.jsonl and the cases' folders), and print "
        "its path. The page works offline: open it in any browser.")
    view.add_argument("folder", type=Path, metavar="DIR", help="a run's folder (runs/<scenario>) or a sweep's "
                      "(runs/sweeps/<name>)")

    nodes = commands.add_parser("nodes", help="list every registered node type with its parameters")
    nodes.add_argument("--format", choices=["text", "markdown"], default="text")

    schema = commands.add_parser("schema", help="print the JSON Schema of a kind of file (for editors)")
    schema.add_argument("--kind", choices=["tree", "object", "scenario", "kitchen"], default="tree")
    return parser


def _robot(args: argparse.Namespace) -> int:
    import numpy as np
    import pinocchio as pin

    from cutpour.kinematics import PR2_ARM_JOINTS, PR2_GRIPPER_FRAMES, PR2_TORSO, FrameTask, RobotModel, solve_pose

    joints = list(PR2_ARM_JOINTS[args.arm]) if args.torso is not None else [PR2_TORSO, *PR2_ARM_JOINTS[args.arm]]
    locked = {PR2_TORSO: args.torso} if args.torso is not None else None
    if args.torso is not None and not 0.0 <= args.torso <= 0.31:
        raise InputError(f"--torso {args.torso}: the PR2's torso lifts between 0 and 0.31 m")
    robot = RobotModel.pr2(joints=joints, locked=locked)
    frame = PR2_GRIPPER_FRAMES[args.arm]
    rpy = np.radians(np.array(args.rpy_deg))
    target = pin.SE3(pin.rpy.rpyToMatrix(*rpy), np.array(args.xyz))
    started = time.perf_counter()
    result = solve_pose(robot, [FrameTask(frame, target)])
    elapsed_ms = (time.perf_counter() - started) * 1e3

    print(f"{frame} to xyz {list(args.xyz)} m, rpy {list(args.rpy_deg)} deg")
    width = max(len(n) for n in robot.joint_names)
    for name, value, lo, hi in zip(robot.joint_names, result.positions, robot.lower, robot.upper):
        unit = "m" if name == PR2_TORSO else "rad"
        bounds = "continuous" if math.isinf(lo) else f"[{lo:+.3f}, {hi:+.3f}]"
        print(f"  {name:<{width}}  {value:+8.4f} {unit:<3}  {bounds}")
    print(
        f"error {result.position_error_m * 1000:.4f} mm, {math.degrees(result.rotation_error_rad):.4f} deg; "
        f"{result.iterations} iterations, {result.restarts} restarts, {elapsed_ms:.2f} ms"
    )
    if not result.success:
        print(f"unreachable: {result.reason}", file=sys.stderr)
        return 1
    return 0


def _folders(option: str, folders: list[str]) -> None:
    """Every folder an option names exists (checked as a file's folders are)."""
    for folder in folders:
        if not Path(folder).is_dir():
            raise InputError(f"{option} {folder}: no such folder")


def _validate(args: argparse.Namespace) -> int:
    from cutpour.files.validate import validate_paths

    _folders("--objects", args.objects)
    _folders("--trees", args.trees)
    report = validate_paths(args.paths, tree_folders=args.trees, object_dirs=args.objects)
    for line in report.lines:
        print(line, file=sys.stderr if report.problems else sys.stdout)
    print(report.summary(), file=sys.stderr if report.problems else sys.stdout)
    return 2 if report.problems else 0


def _bindings(pairs: list[str]) -> dict:
    from cutpour.files.yamlsource import load_yaml_text

    bindings = {}
    for pair in pairs:
        name, sep, text = pair.partition("=")
        if not sep or not name:
            raise InputError(f"--set {pair!r}: expected NAME=VALUE")
        bindings[name] = load_yaml_text(text or "''", f"--set {name}")
    return bindings


def _render(args: argparse.Namespace) -> int:
    from cutpour.language.compiler import TreeLibrary, compile_tree
    from cutpour.language.render import render

    _folders("--trees", args.trees)
    tree = compile_tree(args.tree, _bindings(args.set), library=TreeLibrary(args.trees), placeholders=True)
    sys.stdout.write(render(tree, args.format, with_params=not args.no_params))
    return 0


def _nodes(args: argparse.Namespace) -> int:
    from cutpour.language.nodes_registry import default_registry
    from cutpour.language.reference import node_reference

    sys.stdout.write(node_reference(default_registry(), args.format))
    return 0


def _schema(args: argparse.Namespace) -> int:
    import json

    from cutpour.language.nodes_registry import default_registry
    from cutpour.language.schema import file_schema

    print(json.dumps(file_schema(args.kind, default_registry()), indent=2))
    return 0


def _run(args: argparse.Namespace) -> int:
    from cutpour.running.report import summary_table
    from cutpour.running.scenario_run import RunInterrupted, RunOptions, live_printer, run_scenario

    _folders("--objects", args.objects)
    live = live_printer()
    here = args.record == RECORD_HERE
    options = RunOptions(seed=args.seed, gui=args.gui, record=None if here else args.record, record_here=here,
                         out=args.out, view=not args.no_view, max_seconds=args.max_seconds,
                         object_dirs=tuple(args.objects), live=live)
    stopped: RunInterrupted | None = None
    try:
        report, _, _ = run_scenario(args.scenario, options)
    except RunInterrupted as interrupt:  # what it did so far is written: say so, and exit as the signal asks
        stopped, report = interrupt, interrupt.report
    if live is not None:
        sys.stderr.write("\r\033[K")
    print(summary_table(report))
    out = args.out or Path("runs") / report.scenario
    if stopped is not None:
        print(f"bt-run: interrupted by {stopped.signal_name} at {report.sim_time_s:.1f} s simulated; "
              f"what it did so far: {out / 'report.json'}", file=sys.stderr)
        return stopped.exit_code
    record = out / RECORD_HERE.name if here else args.record
    print(f"report: {out / 'report.json'}" + (f", video: {record}" if record else "")
          + ("" if args.no_view else f", page: {out / 'view.html'}"))
    if args.no_expect:
        return 0 if report.status == "success" else 1
    return 0 if report.expect["passed"] else 1


def _sweep(args: argparse.Namespace) -> int:
    import json

    from cutpour.running.sweeping import dry_run, results_folder, run_sweep

    if args.dry_run:
        for case in dry_run(args.sweep, args.cases, args.seed):
            extra = f"  (drawn again {case['resampled']} times)" if case["resampled"] else ""
            extra += f"  IMPOSSIBLE: {case['problem']}" if case["problem"] else ""
            print(f"case {case['id']}: {json.dumps(case['values'])}{extra}")
        return 0
    summary = run_sweep(args.sweep, workers=args.workers, ray=args.ray, resume=args.resume, cases=args.cases,
                        keep=args.keep, out=args.out, progress=sys.stderr.isatty(), seed=args.seed,
                        view=not args.no_view)
    print(summary.table(), end="")
    folder = args.out or results_folder(summary.data["name"], args.seed)
    print(f"results: {folder / 'cases.jsonl'}, summary: {folder / 'summary.json'}"
          + ("" if args.no_view else f", page: {folder / 'view.html'}"))
    return 0 if summary.passed else 1


def _view(args: argparse.Namespace) -> int:
    from cutpour.faces.view import write_run_page, write_sweep_page

    folder = args.folder
    if (folder / "cases.jsonl").is_file():
        print(write_sweep_page(folder))
    elif (folder / "report.json").is_file():
        if not (folder / "trace.jsonl").is_file():
            raise InputError(f"{folder}: this run kept only its report (a sweep's case without --keep); "
                             "its page needs trace.jsonl")
        print(write_run_page(folder))
    else:
        raise InputError(f"{folder}: not a run's folder (no report.json) nor a sweep's (no cases.jsonl)")
    return 0


_COMMANDS = {"run": _run, "view": _view, "sweep": _sweep, "robot": _robot, "validate": _validate, "render": _render, "nodes": _nodes,
             "schema": _schema}


def main(argv: Sequence[str] | None = None) -> int:
    parser = _parser()
    argv = list(sys.argv[1:] if argv is None else argv)
    if argv and not argv[0].startswith("-") and argv[0] not in _COMMANDS:
        argv.insert(0, "run")  # bt-run SCENARIO
    args = parser.parse_args(argv)
    if args.command is None:
        parser.print_help()
        return 0
    terminate_as_interrupt()
    try:
        if args.command != "robot":  # a broken plug-in: said once, and everything else goes on
            from cutpour.language.nodes_registry import default_registry

            for why in default_registry().plugin_failures:
                print(f"bt-run: warning: {why}", file=sys.stderr)
        return _COMMANDS[args.command](args)
    except InputErrors as errors:  # problems in files: one line each, with file:line:column
        for diagnostic in errors.diagnostics:
            print(diagnostic, file=sys.stderr)
        return 2
    except InputError as error:
        print(f"bt-run: error: {error}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # the reader went away (bt-run nodes | head): nothing more to say to it
        try:  # so that Python's last flush at exit finds no pipe either
            os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        except (OSError, ValueError):  # no file behind stdout (a test's capture): nothing to flush into
            pass
        return exit_code(signal.SIGPIPE)
    except KeyboardInterrupt as stopped:  # what finished is kept (a sweep's cases.jsonl: --resume goes on)
        print("bt-run: interrupted", file=sys.stderr)
        return stopped.exit_code if isinstance(stopped, Interrupted) else exit_code(signal.SIGINT)
    except Exception as error:  # a bug in cutpour: one line here, the traceback in a file
        from cutpour.running.scenario_run import RunCrashed

        culprit = "cutpour"
        if isinstance(error, RunCrashed):
            where, error_file, culprit = error, error.error_file, error.culprit
        else:
            import tempfile
            import traceback

            with tempfile.NamedTemporaryFile("w", prefix="cutpour-error-", suffix=".txt", delete=False) as out:
                out.write("".join(traceback.format_exception(error)))
            where, error_file = f"internal error: {type(error).__name__}: {error}", Path(out.name)
        print(f"bt-run: {where} (a bug in {culprit}; the traceback is in {error_file})", file=sys.stderr)
        return 3


if __name__ == "__main__":
    raise SystemExit(main())
