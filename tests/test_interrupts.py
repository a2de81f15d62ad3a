"""A run stopped by Ctrl-C or SIGTERM keeps what it did, and a run folder holds only its last
run's files (cutpour.running.interrupts, cutpour.running.scenario_run.run_folder)."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest

from cutpour.faces.cli import main

#: Enough of bread_island's trace to be well into its run (it has about 200 events, the first
#: slice near the 60th) and far from its end.
EVENTS_BEFORE_THE_SIGNAL = 40


def _default_signals() -> None:
    # as a terminal starts it: a test run in the background of a shell ignores SIGINT, and a
    # child would inherit that (and rightly leave it ignored, as a sweep's case process does)
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _start(out: Path) -> subprocess.Popen:
    # a fresh process with Python's own handlers (SIGINT raises KeyboardInterrupt), as a terminal's
    return subprocess.Popen([sys.executable, "-m", "cutpour.faces.cli", "bread_island", "--out", str(out), "--no-view"],
                            stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, start_new_session=True,
                            preexec_fn=_default_signals)


def _events(out: Path) -> int:
    """How many events the run's trace.jsonl, written as it goes, holds now."""
    trace = out / "trace.jsonl"
    return trace.read_text().count("\n") if trace.exists() else 0


def _paused_at_events(out: Path, process: subprocess.Popen, count: int) -> int:
    """Stops the run (SIGSTOP) once its trace holds ``count`` events, and returns how many it
    holds. The run is looked at only while stopped, so it cannot end between the look and the
    signal the test then sends: on a loaded machine the rest of the run can take less time
    than one look of the test's takes to come round."""
    deadline = time.monotonic() + 120
    while time.monotonic() < deadline and process.poll() is None:
        os.kill(process.pid, signal.SIGSTOP)
        _, status = os.waitpid(process.pid, os.WUNTRACED)
        if not os.WIFSTOPPED(status):  # it ended just now
            process.returncode = os.waitstatus_to_exitcode(status)
            break
        if (seen := _events(out)) >= count:
            return seen
        os.kill(process.pid, signal.SIGCONT)
        time.sleep(0.02)
    raise AssertionError(f"the run ended or stalled before its trace held {count} events: {process.communicate()}")


def _signal_and_go_on(process: subprocess.Popen, signum: int) -> None:
    """``signum`` to the stopped run, which then goes on and finds it."""
    os.kill(process.pid, signum)
    os.kill(process.pid, signal.SIGCONT)


@pytest.mark.parametrize("signum, code", [(signal.SIGINT, 130), (signal.SIGTERM, 143)])
def test_a_stopped_run_writes_its_report_trace_and_states_so_far(signum: int, code: int, tmp_path: Path) -> None:
    out = tmp_path / "run"
    process = _start(out)
    _paused_at_events(out, process, EVENTS_BEFORE_THE_SIGNAL)
    _signal_and_go_on(process, signum)
    stdout, stderr = process.communicate(timeout=120)
    assert process.returncode == code, (stdout, stderr)
    assert "Traceback" not in stdout + stderr
    assert f"interrupted by {signal.Signals(signum).name}" in stderr and "interrupted in" in stdout
    report = json.loads((out / "report.json").read_text())
    assert report["status"] == "interrupted" and report["stopped_by"] == signal.Signals(signum).name
    assert report["expect"]["passed"] is False
    assert {"check": "status", "expected": "success", "actual": "interrupted", "passed": False} in report["expect"]["checks"]
    assert 0 < report["sim_time_s"] < 22.0 and len(report["outcome"]["slices"]) < 9  # the run's end never came
    trace = [json.loads(line) for line in (out / "trace.jsonl").read_text().splitlines()]
    assert len(trace) >= EVENTS_BEFORE_THE_SIGNAL and [e["seq"] for e in trace] == list(range(1, len(trace) + 1))
    assert trace[-1]["tick"] <= report["ticks"] and trace[-1]["sim_time_s"] <= report["sim_time_s"] + 1e-9
    assert trace[0]["tick"] == 1 and not any(e["node"] == "cut" and e["status"] == "SUCCESS" for e in trace)
    states = np.load(out / "states.npz")
    assert states["t"].shape == (report["ticks"],) and states["q"].shape[0] == report["ticks"]
    assert states["t"][-1] == pytest.approx(report["sim_time_s"], abs=1e-3)
    assert (out / "tree.json").is_file() and not (out / "view.html").exists()  # --no-view
    slices = [e for e in trace if e["status"] == "SUCCESS" and e["node"].endswith("slice_up")]
    assert len(slices) == len(report["outcome"]["slices"])  # the slices it reports are those the trace saw cut


def test_a_run_killed_outright_leaves_the_events_of_every_tick_it_finished(tmp_path: Path) -> None:
    out = tmp_path / "run"
    process = _start(out)
    seen = _paused_at_events(out, process, EVENTS_BEFORE_THE_SIGNAL)
    os.killpg(process.pid, signal.SIGKILL)
    process.communicate(timeout=60)
    lines = (out / "trace.jsonl").read_text().splitlines()
    assert len(lines) >= seen and all(json.loads(line)["seq"] == i + 1 for i, line in enumerate(lines))
    assert not (out / "report.json").exists()  # nothing could write it: the trace is what is left


def test_expect_status_interrupted_is_refused(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "s.yaml"
    text = Path(__file__).parent.joinpath("scenarios", "bread_check.yaml").read_text()
    path.write_text(text.replace("tree_dirs: [../trees]", f"tree_dirs: [{Path(__file__).parent / 'trees'}]")
                    .replace("status: success", "status: interrupted"))
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err
    assert f"{path}:" in err and "expect.status" in err and "interrupted" in err
    assert "'success', 'failure' or 'timeout'" in err or "success" in err


def test_a_run_folder_holds_only_its_last_runs_files(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                                     capsys: pytest.CaptureFixture[str]) -> None:
    """An earlier run's page, video and states are gone after a run that crashed at its first
    tick (today's page is of the error); what the user keeps in the folder stays."""
    out = tmp_path / "run"
    out.mkdir()
    for name in ("view.html", "video.webm", "states.npz", "error.txt", "tree.json"):
        (out / name).write_text("from an earlier run")
    (out / "notes.md").write_text("mine")
    (out / "old").mkdir()

    def boom(*args: object, **kwargs: object) -> None:
        raise RuntimeError("boom: a bug")

    monkeypatch.setattr("cutpour.nodes.cutting.ResolveCut.update", boom)
    assert main(["bread_island", "--out", str(out)]) == 3
    capsys.readouterr()
    left = sorted(p.name for p in out.iterdir())
    assert left == ["error.txt", "notes.md", "old", "report.json", "trace.jsonl", "tree.json", "view.html"]
    assert json.loads((out / "report.json").read_text())["status"] == "error"
    assert "boom: a bug" in (out / "error.txt").read_text() and (out / "notes.md").read_text() == "mine"
    page = (out / "view.html").read_text()
    assert "from an earlier run" not in page and '"status":"error"' in page


@pytest.mark.parametrize("make, says", [
    (lambda tmp: (tmp / "afile").write_text("x") and tmp / "afile", "a file of that name is in the way"),
    (lambda tmp: tmp / ("n" * 300), "cannot make this folder: File name too long"),
])
def test_an_out_folder_that_cannot_be_is_refused_before_the_run(make, says: str, tmp_path: Path,
                                                                monkeypatch: pytest.MonkeyPatch,
                                                                capsys: pytest.CaptureFixture[str]) -> None:
    out = make(tmp_path)

    def no_world(*args: object, **kwargs: object) -> None:
        raise AssertionError("the world was built: the run started before its folder was checked")

    monkeypatch.setattr("cutpour.world.scene.World.build", no_world)
    assert main(["bread_island", "--out", str(out), "--no-view"]) == 2
    err = capsys.readouterr().err
    assert says in err and err.count("\n") == 1


def test_a_name_too_long_for_a_folder_is_refused_by_validation(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "long.yaml"
    path.write_text(Path(__file__).parent.joinpath("scenarios", "bread_check.yaml").read_text()
                    .replace("name: bread_check", "name: " + "b" * 300)
                    .replace("tree_dirs: [../trees]", f"tree_dirs: [{Path(__file__).parent / 'trees'}]"))
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err
    assert f"{path}:1:" in err and "at most 100 characters" in err


def test_the_python_api_raises_run_interrupted_with_the_report_so_far(tmp_path: Path) -> None:
    """cutpour.run under Ctrl-C (a SIGINT to this process once the run is well under way):
    RunInterrupted, a KeyboardInterrupt, carrying the report of the run so far, its files
    written; the handler this process had is back afterwards."""
    import threading

    import cutpour
    from cutpour.running.scenario_run import RunInterrupted

    out = tmp_path / "run"
    late: list[int] = []
    before = signal.signal(signal.SIGINT, lambda signum, frame: late.append(signum))  # a signal after the run
    mine = signal.getsignal(signal.SIGINT)

    def interrupt_when_under_way() -> None:
        deadline = time.monotonic() + 120
        while time.monotonic() < deadline:
            if _events(out) >= EVENTS_BEFORE_THE_SIGNAL:
                os.kill(os.getpid(), signal.SIGINT)
                return
            time.sleep(0.02)

    watcher = threading.Thread(target=interrupt_when_under_way, daemon=True)
    watcher.start()
    try:
        with pytest.raises(RunInterrupted) as stopped:
            cutpour.run("bread_island", out=out, view=False)
        watcher.join(timeout=10)
        assert signal.getsignal(signal.SIGINT) is mine and not late
    finally:
        signal.signal(signal.SIGINT, before)
    assert isinstance(stopped.value, KeyboardInterrupt) and stopped.value.exit_code == 130
    report = stopped.value.report
    assert report.status == "interrupted" and report.stopped_by == "SIGINT" and len(report.outcome["slices"]) < 9
    assert json.loads((out / "report.json").read_text())["status"] == "interrupted"
    assert np.load(out / "states.npz")["t"].shape == (report.ticks,)
