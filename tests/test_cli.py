"""``bt-run`` as a user runs it: exit codes and messages, never a traceback."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from cutpour.faces.cli import main


def test_reachable_pose_exits_0_and_shows_the_joints(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["robot", "--arm", "left", "--xyz", "0.55", "0.25", "0.85"]) == 0
    out = capsys.readouterr().out
    assert "l_elbow_flex_joint" in out and "continuous" in out
    assert "error 0.0" in out


def test_unreachable_pose_exits_1_with_the_reason(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["robot", "--xyz", "2.0", "0.0", "0.9"]) == 1
    assert "unreachable" in capsys.readouterr().err


@pytest.mark.parametrize(
    "argv, message",
    [
        (["robot", "--xyz", "0.5", "nan", "0.8"], "expected a finite number, got 'nan'"),
        (["robot", "--xyz", "0.5", "0.8"], "--xyz"),
        (["robot", "--arm", "middle", "--xyz", "0.5", "0", "0.8"], "invalid choice: 'middle'"),
        (["robot", "--xyz", "0.5", "0", "0.8", "--torso", "0.5"], "between 0 and 0.31 m"),
        (["weisswurst_island", "--seed", "-1"], "expected a seed of 0 or more, got -1"),
        (["run", "weisswurst_island", "--seed=-5"], "expected a seed of 0 or more, got -5"),
        (["weisswurst_island", "--objects", "/no/such/folder"], "--objects /no/such/folder: no such folder"),
        (["validate", "weisswurst_island", "--trees", "/no/such/folder"], "--trees /no/such/folder: no such folder"),
        (["weisswurst_island", "--seed", "x"], "expected a whole number, got 'x'"),
        (["weisswurst_island", "--max-seconds", "-5"], "expected a number above 0, got '-5'"),
        (["weisswurst_island", "--record", "clip.avi"], "--record clip.avi: expected a .webm, .mp4 or .gif file name"),
        (["weisswurst_islnd"], "did you mean 'weisswurst_island'?"),
        (["robot", "--xyz", "1e308", "0", "0"], "expected a position within 10 m of the base, got '1e308'"),
        (["robot", "--xyz", "0.5", "0", "0.8", "--rpy-deg", "0", "1e300", "0"], "expected an angle within 1080 deg"),
        (["sweep", "cut_island", "--cases", "1000000000"], "expected 1 to 100,000 cases, got 1,000,000,000"),
        (["sweep", "cut_island", "--dry-run", "--cases", "100001"], "expected 1 to 100,000 cases, got 100,001"),
        (["sweep", "cut_island", "--ray", "127.0.0.1:1", "--cases", "2"], "--ray 127.0.0.1:1: no Ray cluster answers there"),
        (["sweep", "cut_island", "--ray", "nowhere", "--cases", "2"], "expected host:port"),
    ],
)
def test_bad_input_exits_2_without_traceback(argv: list[str], message: str, capsys: pytest.CaptureFixture[str]
                                             ) -> None:
    if argv[0] == "sweep" and "--ray" in argv:  # a Ray client is not for the test process: its own
        run = subprocess.run([sys.executable, "-m", "cutpour.faces.cli", *argv], capture_output=True, text=True)
        code, err = run.returncode, run.stderr
    else:
        try:
            code = main(argv)
        except SystemExit as exit_:  # argparse's own refusals
            code = exit_.code
        err = capsys.readouterr().err
    assert code == 2
    assert message in err
    assert "Traceback" not in err


def test_bad_input_from_the_command_line_is_one_line_and_exit_2() -> None:
    """The same as a user meets it: the installed command, its exit code, its last line."""
    run = subprocess.run([sys.executable, "-m", "cutpour.faces.cli", "weisswurst_islnd"], capture_output=True, text=True)
    assert run.returncode == 2 and "Traceback" not in run.stderr
    assert run.stderr.strip().splitlines()[-1].endswith("did you mean 'weisswurst_island'?"), run.stderr


def test_a_run_out_of_time_is_a_timeout_that_expect_can_ask_for(tmp_path: Path) -> None:
    from cutpour.files.scenario import builtin_scenarios_dir

    text = (builtin_scenarios_dir() / "weisswurst_island.yaml").read_text()
    start = text.index("expect:")
    path = tmp_path / "short.yaml"
    path.write_text(text[:start] + "expect: {status: timeout}\n")
    run = subprocess.run([sys.executable, "-m", "cutpour.faces.cli", str(path), "--max-seconds", "1", "--out",
                          str(tmp_path / "out")], capture_output=True, text=True)
    assert run.returncode == 0, run.stdout + run.stderr
    assert "ok   status: expected timeout, got timeout" in run.stdout
    assert json.loads((tmp_path / "out" / "report.json").read_text())["status"] == "timeout"


def test_the_node_reference_lists_subtree_and_what_nodes_write(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["nodes"]) == 0
    out = capsys.readouterr().out
    assert "subtree  [subtree]" in out and "tree: a string, required" in out
    assert "writes: tool (object), knife_arm (str), hold_arm (str), slices (list), hold_x (float)" in out


def test_record_without_a_file_puts_the_video_beside_the_page_and_no_view_writes_none(
        tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    out = tmp_path / "run"
    assert main(["weisswurst_island", "--record", "--max-seconds", "0.5", "--no-expect", "--out", str(out)]) in (0, 1)
    printed = capsys.readouterr().out
    assert f"video: {out / 'video.webm'}" in printed and f"page: {out / 'view.html'}" in printed
    assert (out / "video.webm").stat().st_size > 1000
    assert '"video":"video.webm"' in (out / "view.html").read_text()  # linked relatively, beside it
    bare = tmp_path / "bare"
    assert main(["weisswurst_island", "--no-view", "--max-seconds", "0.5", "--no-expect", "--out", str(bare)]) in (0, 1)
    assert (bare / "report.json").is_file() and not (bare / "view.html").exists()


def test_an_unknown_renderer_is_exit_2_before_anything_runs(tmp_path: Path) -> None:
    import os

    run = subprocess.run([sys.executable, "-m", "cutpour.faces.cli", "weisswurst_island", "--record", "--out", str(tmp_path)],
                         capture_output=True, text=True, env=dict(os.environ, CUTPOUR_RENDERER="vulkan"))
    assert run.returncode == 2 and "CUTPOUR_RENDERER=vulkan: expected egl or tiny" in run.stderr
    assert not (tmp_path / "report.json").exists()


@pytest.mark.parametrize("argv", [["nodes"], ["schema"], ["validate", "scenarios"], ["render", "trees/cut.yaml", "--set",
                                                                                     "object=bread"]])
def test_output_into_a_closed_pipe_ends_quietly(argv: list[str]) -> None:
    """`bt-run nodes | head -1`: the reader went away; no "internal error", no traceback file,
    the exit status a shell gives a process its pipe closed on (141, 128 + SIGPIPE)."""
    root = Path(__file__).resolve().parents[1]
    reader = subprocess.Popen(["head", "-c", "1"], stdin=subprocess.PIPE, stdout=subprocess.DEVNULL)
    writer = subprocess.run([sys.executable, "-m", "cutpour.faces.cli", *argv, *(["--format", "markdown"] if argv == ["nodes"]
                                                                           else [])],
                            stdout=reader.stdin, stderr=subprocess.PIPE, text=True, cwd=root, timeout=120)
    reader.stdin.close()
    reader.wait()
    assert writer.returncode in (0, 141), writer.stderr  # 0: it had written all before the reader left
    assert writer.stderr == "" or "warning" in writer.stderr


def test_a_closed_pipe_is_exit_141_without_a_traceback(monkeypatch: pytest.MonkeyPatch,
                                                       capsys: pytest.CaptureFixture[str]) -> None:
    def closed(*args: object, **kwargs: object) -> int:
        raise BrokenPipeError(32, "Broken pipe")

    monkeypatch.setattr("cutpour.faces.cli._nodes", closed)
    monkeypatch.setitem(__import__("cutpour.faces.cli", fromlist=["_COMMANDS"])._COMMANDS, "nodes", closed)
    assert main(["nodes"]) == 141
    assert capsys.readouterr().err == ""


def test_a_control_character_in_a_file_is_named_with_its_line_and_column(tmp_path: Path,
                                                                         capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "s.yaml"
    path.write_bytes(b"name: x\nkitchen: kit\x00chen\n")
    assert main(["validate", str(path)]) == 2
    err = capsys.readouterr().err
    assert f"{path}:2:13: not valid YAML: character U+0000 is not allowed" in err and "Traceback" not in err
