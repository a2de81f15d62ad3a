"""A bug inside a node or the world ends the run with exit code 3: report.json says status
``error`` with the node and the message, the traceback goes to error.txt, and the terminal
gets one line saying where it is, never the traceback itself."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from cutpour.faces.cli import main


def _boom(*args: object, **kwargs: object) -> None:
    raise RuntimeError("boom: a bug")


@pytest.mark.parametrize("target, where", [
    ("cutpour.nodes.manipulation.Detect.update", "node cut/pick_up/sequence/detect"),
    ("cutpour.world.scene.World.step", "the world"),
])
def test_a_bug_is_exit_3_with_a_report_and_the_traceback_in_a_file(target: str, where: str, tmp_path: Path,
                                                                   monkeypatch: pytest.MonkeyPatch,
                                                                   capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.setattr(target, _boom)
    out = tmp_path / "run"
    assert main(["bread_island", "--out", str(out)]) == 3
    captured = capsys.readouterr()
    lines = [line for line in captured.err.splitlines() if line.strip()]
    assert len(lines) == 1 and "Traceback" not in captured.err + captured.out
    assert lines[0].startswith(f"bt-run: internal error in {where}: boom: a bug") and str(out / "error.txt") in lines[0]
    report = json.loads((out / "report.json").read_text())
    assert report["status"] == "error" and report["expect"]["passed"] is False
    assert report["error"]["message"] == "boom: a bug" and report["error"]["exception"] == "RuntimeError"
    assert report["error"]["node"] == (where.removeprefix("node ") if where.startswith("node") else None)
    assert "Traceback" in (out / "error.txt").read_text() and "_boom" in (out / "error.txt").read_text()


def test_a_bug_outside_a_run_is_exit_3_too(monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]) -> None:
    monkeypatch.setattr("cutpour.files.validate.validate_paths", _boom)
    assert main(["validate", "bread_island"]) == 3
    err = capsys.readouterr().err
    assert err.startswith("bt-run: internal error: RuntimeError: boom: a bug") and "Traceback" not in err
    error_file = Path(err.rsplit("traceback is in ", 1)[1].rstrip(")\n"))
    assert "Traceback" in error_file.read_text()
    error_file.unlink()
