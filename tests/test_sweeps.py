"""Sweeps: the same seed gives the same cases and, case by case, the same outcomes, from the
process pool and from Ray, in a fresh process or a reused one; a sweep killed halfway and
resumed ends with every case exactly once; a worker killed mid-case is run again and recorded;
a malformed sweep file is exit 2 with file:line."""

from __future__ import annotations

import json
import os
import re
import signal
import subprocess
import sys
import time
from pathlib import Path

import pytest
from shapely.geometry import Point, box

from cutpour.faces.cli import main
from cutpour.errors import InputError
from cutpour.files.sampling import standing_region
from cutpour.files.scenario import load_scenario
from cutpour.running.sweep_runner import LocalPool, run_case
from cutpour.running.sweeping import dry_run, run_sweep, wilson

from shared_runs import SMALL, small_sweep

pytestmark = pytest.mark.xdist_group("sweeps")

#: What must be the same whoever ran a case (not the wall time).
SAME = ("id", "values", "expect_met", "status", "reason", "failures", "slices", "thickness_mm", "poured", "spilled",
        "retries", "sim_time_s", "ticks")



@pytest.fixture
def small(tmp_path: Path) -> Path:
    path = tmp_path / "small.yaml"
    path.write_text(SMALL)
    return path


def _same(records: list[dict]) -> list[tuple]:
    return sorted(tuple(json.dumps(r.get(k), sort_keys=True) for k in SAME) for r in records)


def _records(folder: Path) -> list[dict]:
    return [json.loads(line) for line in (folder / "cases.jsonl").read_text().splitlines()]


def test_the_same_seed_gives_the_same_cases(small: Path) -> None:
    first, again = list(dry_run(str(small))), list(dry_run(str(small)))
    assert first == again and len(first) == 4
    assert len({json.dumps(c["values"], sort_keys=True) for c in first}) == 4
    more = list(dry_run(str(small), cases=6))
    assert more[:4] == first  # a case is the same whatever the number of cases around it


def test_another_seed_draws_the_cases_of_a_file_with_that_seed(small: Path, tmp_path: Path, capsys) -> None:
    """`--seed N` is the sweep file with `seed: N` (the contract's other seeds, without copying
    the file), and its results are never resumed into those of the file's seed."""
    copy = tmp_path / "small_seed3.yaml"
    copy.write_text(SMALL.replace("seed: 11\n", "seed: 3\n"))
    assert list(dry_run(str(small), seed=3)) == list(dry_run(str(copy)))
    assert list(dry_run(str(small), seed=3)) != list(dry_run(str(small)))
    assert main(["sweep", str(small), "--seed", "3", "--cases", "2", "--dry-run"]) == 0
    printed = capsys.readouterr().out.splitlines()
    assert main(["sweep", str(copy), "--dry-run"]) == 0
    assert printed == [line for line in capsys.readouterr().out.splitlines() if line.startswith(("case 0:", "case 1:"))]
    with pytest.raises(SystemExit) as refused:  # argparse's own refusal
        main(["sweep", str(small), "--seed", "-1", "--dry-run"])
    bad = capsys.readouterr()
    assert refused.value.code == 2
    assert "--seed: expected a seed of 0 or more" in bad.err and not bad.out
    from cutpour.running.sweep_runner import sweep_fingerprint

    assert sweep_fingerprint(small, extra="seed=3") != sweep_fingerprint(small)


def test_pool_and_ray_give_the_same_outcomes_case_by_case(small: Path, tmp_path: Path) -> None:
    pool, folder = small_sweep()  # the pool's run, with --keep (its pages are tested in test_pages)
    ray = run_sweep(str(small), workers=2, ray=True, cases=2, out=tmp_path / "ray")  # a case on each worker
    assert _same([r for r in _records(folder) if r["id"] < 2]) == _same(_records(tmp_path / "ray"))
    assert ray.data["cases"] == 2 and pool.data["cases"] == 4
    assert any(r["slices"] >= 2 for r in _records(folder))  # they really cut
    summary = json.loads((folder / "summary.json").read_text())
    assert summary["success_interval_95"] == [round(x, 4) for x in wilson(pool.data["met"], 4)]
    assert (folder / "cases" / "00000" / "trace.jsonl").is_file()  # --keep
    assert not (tmp_path / "ray" / "cases" / "00000" / "trace.jsonl").exists()  # kept only with --keep
    assert not (tmp_path / "ray" / "cases" / "00000" / "view.html").exists()


def test_a_reused_process_gives_the_trace_of_a_fresh_one(small: Path, tmp_path: Path) -> None:
    """Nothing carries from one case to the next: a case run after another in the same process
    (as on a Ray worker, its caches warm) writes the same trace, byte for byte, as the same
    case in a new process of its own and as the pool's process for it, forked from the sweep's
    process with the robot's geometry and the modules already loaded."""
    from cutpour.files.sweep_file import load_sweep
    from cutpour.running.sweeping import _specs

    sweep, _, scenario_path, base, loaded = load_sweep(str(small))
    specs = list(_specs(sweep, base, scenario_path, loaded.kitchen, tmp_path / "reused", True, None))
    in_this_process = [run_case(specs[0]), run_case(specs[1])]
    fresh_spec = {**specs[1], "out": str(tmp_path / "fresh")}
    ran = subprocess.run([sys.executable, "-c", "import json, sys; from cutpour.running.sweep_runner import run_case; "
                          "run_case(json.loads(sys.argv[1]))", json.dumps(fresh_spec)], capture_output=True, text=True,
                         timeout=600)
    assert ran.returncode == 0, ran.stderr
    _, folder = small_sweep()  # the pool's, with --keep
    pooled = [r for r in _records(folder) if r["id"] == specs[1]["id"]]
    assert _same([in_this_process[1]]) == _same(pooled)
    trace = (Path(specs[1]["out"]) / "trace.jsonl").read_bytes()
    assert trace == (tmp_path / "fresh" / "trace.jsonl").read_bytes()
    assert trace == (folder / "cases" / f"{specs[1]['id']:05d}" / "trace.jsonl").read_bytes()


def test_a_killed_sweep_resumes_with_every_case_exactly_once(small: Path, tmp_path: Path) -> None:
    out = tmp_path / "out"
    three = ["--cases", "3"]
    sweep = subprocess.Popen([sys.executable, "-m", "cutpour.faces.cli", "sweep", str(small), "--workers", "1",
                              "--out", str(out), *three], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    results = out / "cases.jsonl"
    deadline = time.time() + 120
    while time.time() < deadline and not (results.is_file() and results.read_text().count("\n") >= 1):
        time.sleep(0.05)
    sweep.send_signal(signal.SIGKILL)
    sweep.wait()
    done = _records(out)
    assert 0 < len(done) < 3  # killed halfway: some cases done, not all
    missing = min({0, 1, 2} - {r["id"] for r in done})
    with (results).open("a") as torn:  # a line cut short by the kill
        torn.write(f'{{"id": {missing}, "val')
    assert main(["sweep", str(small), "--workers", "2", "--out", str(out), "--resume", *three]) in (0, 1)
    assert sorted(r["id"] for r in _records(out)) == [0, 1, 2]
    small.write_text(SMALL.replace("seed: 11", "seed: 12"))
    assert main(["sweep", str(small), "--out", str(out), "--resume", *three]) == 2  # changed since: refused


def test_a_worker_killed_mid_case_is_run_again_then_recorded(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    """The first try of case 0 dies (SIGKILL); its second try runs; a case whose every try
    dies is recorded as an error with the reason, and the others go on."""
    marker = tmp_path / "died-once"

    def dying(spec: dict) -> dict:
        if spec["id"] == 0 and not marker.exists():
            marker.write_text("x")
            os.kill(os.getpid(), signal.SIGKILL)
        if spec["id"] == 1:
            os.kill(os.getpid(), signal.SIGKILL)
        return {"id": spec["id"], "values": {}, "expect_met": True, "status": "success", "failures": []}

    monkeypatch.setattr("cutpour.running.sweep_runner.run_case", dying)
    specs = [{"id": i, "values": {}} for i in range(3)]
    records = {r["id"]: r for r in LocalPool(2).run(specs)}
    assert records[0]["status"] == "success" and records[2]["status"] == "success"
    assert records[1]["status"] == "error" and records[1]["reason"] == "the worker died twice (exit code -9)"


@pytest.mark.parametrize("change, message", [
    ("cases: 4", "cases: Input should be greater than or equal to 1"),
    ("objects.weisswurst.at:", "vary 'objects.wurst.at': objects has no 'wurst'; did you mean 'weisswurst'?"),
    ("{integers: [0, 1000]}", "integers: [low, high] with low <= high"),
    ("scenario: weisswurst_island", "no scenario file or built-in scenario 'weisswurst_iland'"),
    # a choice that replaces the mapping a later path goes into (the fuzz test found it)
    ("vary:\n", "vary 'objects.weisswurst.at': objects is a single value: nothing below it"),
])
def test_a_malformed_sweep_file_is_exit_2_with_its_place(change: str, message: str, small: Path,
                                                         capsys: pytest.CaptureFixture[str]) -> None:
    broken = {"cases: 4": "cases: 0", "objects.weisswurst.at:": "objects.wurst.at:",
              "{integers: [0, 1000]}": "{integers: [1000, 0]}",
              "scenario: weisswurst_island": "scenario: weisswurst_iland",
              "vary:\n": "vary:\n  objects: {choice: [null]}\n"}[change]
    small.write_text(SMALL.replace(change, broken))
    for argv in (["validate", str(small)], ["sweep", str(small)]):
        assert main(argv) == 2
        err = capsys.readouterr().err
        assert message in err and f"{small}:" in err and "Traceback" not in err, err


def test_on_surface_keeps_to_what_the_robot_can_stand_at() -> None:
    kitchen = load_scenario("bread_sink").kitchen
    region = standing_region(kitchen, "sink_area", margin=0.12, reach=0.40)
    x0, y0, x1, y1 = region.bounds
    assert x0 >= 1.1 + 0.12 - 1e-9 and x1 <= 1.75 - 0.12 + 1e-9  # the margin from the edges
    basin = kitchen.sink
    assert region.intersection(box(basin.center[0] - basin.size[0] / 2, basin.center[1] - basin.size[1] / 2,
                                   basin.center[0] + basin.size[0] / 2, basin.center[1] + basin.size[1] / 2)).area == 0
    # the wall behind the sink area: no standing there, so nothing is placed only in reach of it
    assert not region.contains(Point(1.62, 0.0)) and region.contains(Point(1.3, 0.0))


def test_the_python_api_runs_a_dict_and_a_sweep(small: Path, tmp_path: Path) -> None:
    import yaml

    import cutpour

    from cutpour.files.scenario import builtin_scenarios_dir

    scenario = yaml.safe_load((builtin_scenarios_dir() / "weisswurst_island.yaml").read_text())
    report = cutpour.run(scenario, out=str(tmp_path / "run"), seed=2)  # a YAML 1.1 `on:` key comes back
    assert report.status == "success" and len(report.outcome["slices"]) == 2  # clear of the holding fingers
    summary = cutpour.sweep(small, workers=1, cases=1, out=tmp_path / "sweep")
    assert summary.data["cases"] == 1 and summary.success_rate in (0.0, 1.0)


def test_a_ray_cluster_left_by_a_killed_sweep_is_stopped_and_no_other(tmp_path: Path,
                                                                        monkeypatch: pytest.MonkeyPatch) -> None:
    from cutpour.running import sweep_runner

    session = f"/tmp/ray/session_left_behind_{os.getpid()}"
    left = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(600)", session])
    other = subprocess.Popen([sys.executable, "-c", "import time; time.sleep(600)", "/tmp/ray/session_other"])
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    note = tmp_path / "ray-cluster.json"
    note.write_text(json.dumps({"pid": dead.pid, "session": session}))  # its sweep is gone
    monkeypatch.setattr(sweep_runner, "RAY_NOTE", note)
    try:
        sweep_runner._stop_left_behind()
        assert left.wait(timeout=10) == -signal.SIGKILL and not note.exists()
        assert other.poll() is None  # another cluster's process is left alone
        note.write_text(json.dumps({"pid": os.getpid(), "session": "/tmp/ray/session_other"}))
        sweep_runner._stop_left_behind()  # its sweep still runs: nothing is stopped
        assert other.poll() is None and note.exists()
    finally:
        for process in (left, other):
            process.kill()
            process.wait()


def _local_sweep(folder: Path, tree_doc: str = "Wait, then succeed.") -> Path:
    """A sweep of a scenario of its own, whose task is a tree of its own: every file a case
    reads is in ``folder``."""
    (folder / "trees").mkdir(exist_ok=True)
    (folder / "trees" / "pause.yaml").write_text(
        f"name: pause\ndoc: {tree_doc}\nroot: {{sequence: {{children: [{{wait: {{seconds: 0.2}}}}, {{succeed: {{}}}}]}}}}\n")
    scenario = (Path(__file__).parent / "scenarios" / "bread_check.yaml").read_text()
    (folder / "s.yaml").write_text(scenario.replace("tree_dirs: [../trees]", "tree_dirs: [trees]")
                                   .replace("task: {tree: pause_then_succeed, with: {seconds: 1.0}}", "task: {tree: pause}")
                                   .replace("  slices: {min: 6}\n", ""))
    (folder / "sweep.yaml").write_text("name: local\nscenario: s.yaml\ncases: 3\nseed: 1\n"
                                       "vary:\n  objects.bread.yaw_deg: {uniform: [0, 30]}\n")
    return folder / "sweep.yaml"


def test_resume_refuses_results_that_another_version_of_any_file_made(tmp_path: Path) -> None:
    from cutpour.files.sweep_file import load_sweep
    from cutpour.running.sweeping import sweep_inputs

    path = _local_sweep(tmp_path)
    sweep, file, scenario_path, _, loaded = load_sweep(str(path))
    read = sweep_inputs(file, scenario_path, loaded)
    assert {tmp_path / "sweep.yaml", tmp_path / "s.yaml", tmp_path / "trees" / "pause.yaml"} <= set(read)
    assert any(p.name == "kitchen.yaml" for p in read) and any(p.name == "bread.yaml" for p in read)
    out = tmp_path / "out"
    first = run_sweep(str(path), workers=1, out=out, view=False)
    assert first.data["cases"] == 3
    _local_sweep(tmp_path, tree_doc="Wait, then succeed, said otherwise.")  # the tree changed, not the sweep
    with pytest.raises(InputError, match="--resume: the sweep file or its scenario changed"):
        run_sweep(str(path), workers=1, out=out, resume=True, view=False)


@pytest.mark.parametrize("line, says", [
    ("[1, 2]", "a case's record is a JSON object, not list"),
    ('{"id": 1, "expect_met": true}', "the record of case 1 has no values or no expect_met"),
    ('{"id": "1", "values": {}, "expect_met": true}', "a case's id is a whole number, not '1'"),
    ('{"id": 7, "values": {}, "expect_met": true}', "case 7 is not one of this sweep's 3 cases"),
    ("not json", "not a case's record (not JSON)"),
])
def test_resume_refuses_a_results_file_with_what_no_case_wrote(line: str, says: str, tmp_path: Path) -> None:
    from cutpour.running.sweep_runner import Results

    folder = tmp_path / "out"
    Results(folder, "abc", 3, False).close()
    good = json.dumps({"id": 0, "values": {}, "expect_met": True})
    (folder / "cases.jsonl").write_text(f"{good}\n{line}\n{good}\n")
    with pytest.raises(InputError) as refused:
        Results(folder, "abc", 3, True)
    assert str(refused.value).startswith(f"{folder / 'cases.jsonl'}:2: --resume: {says}")
    (folder / "cases.jsonl").write_text(f"{good}\n" + '{"id": 1, "val')  # a last line cut short by a kill
    kept = Results(folder, "abc", 3, True)
    kept.close()
    assert list(kept.done) == [0]


SWEEP_MISTAKES = {
    "a scalar for a position": ("  objects.weisswurst.at: {uniform: [[-0.94, 0.86], [-0.90, 0.90]]}",
                                "  objects.weisswurst.at: {uniform: [0, 1]}",
                                ":7:3: no case can be drawn: each of the first 3 was impossible in 201 draws; the first: "
                                "objects.weisswurst.at: Input should be a valid tuple"),
    "a seed drawn from floats": ("  seed: {integers: [0, 1000]}", "  seed: {uniform: [0, 1000]}",
                                 ":9:3: no case can be drawn: each of the first 3 was impossible in 201 draws; the first: "
                                 "seed: Input should be a valid integer"),
    "objects 50 m apart": ("expect: {success_rate", "constraints: {min_distance: 50}\nexpect: {success_rate",
                           ":11:29: no case can be drawn: each of the first 3 was impossible in 201 draws; the first: "
                           "the knife and the weisswurst are 0.325 m apart, closer than 50.0 m"),
    "a margin wider than the surface": ("  objects.weisswurst.yaw_deg: {uniform: [-10, 10]}",
                                        "  objects.weisswurst.yaw_deg: {uniform: [-10, 10]}\n"
                                        "  objects.knife.at: {on_surface: {surface: island, margin: 5}}",
                                        ":9:3: no case can be drawn: each of the first 3 was impossible in 201 draws; "
                                        "the first: no place on the surface"),
    "weights past what a number holds": ("  faults: {choice: [[], [{kind: slip, object: knife, at: {node: slice_down, "
                                         "start: 2}}]]}",
                                         "  faults: {choice: {values: [[], []], weights: [1e308, 1e308]}}",
                                         ":10:20: vary.faults.choice: the weights add up to more than a number can hold"),
    "a negative weight": ("  faults: {choice: [[], [{kind: slip, object: knife, at: {node: slice_down, start: 2}}]]}",
                          "  faults: {choice: {values: [[], []], weights: [1, -1]}}",
                          ":10:52: vary.faults.choice.weights[1]: Input should be greater than or equal to 0"),
}


@pytest.mark.parametrize("mistake", sorted(SWEEP_MISTAKES))
def test_a_sweep_that_cannot_run_a_case_is_refused_in_one_line(mistake: str, tmp_path: Path,
                                                               capsys: pytest.CaptureFixture[str]) -> None:
    old, new, says = SWEEP_MISTAKES[mistake]
    assert old in SMALL
    path = tmp_path / "small.yaml"
    path.write_text(SMALL.replace(old, new))
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err
    problems = [line for line in err.splitlines() if line.startswith(str(path))]
    assert len(problems) == 1, err
    assert problems[0].startswith(f"{path}{says}"), problems[0]
    assert not re.search(r"function-after|constrained-|list\[|\bWeighted\b", err)


def test_a_dry_run_prints_each_case_as_it_is_drawn(small: Path) -> None:
    cases = dry_run(str(small), cases=100_000)
    first = next(cases)
    assert first["id"] == 0 and next(cases)["id"] == 1  # without drawing the other 99,998 first
