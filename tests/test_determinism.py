"""A run is a function of its files and its seed, whatever BLAS kernel or SIMD path numpy
picks on the machine (docs/determinism.md): one cut and two pours, each run in fresh processes
under three settings, write the same trace.jsonl byte for byte and the same report.json but
for its wall times. benchmarks/determinism.py does the same for every scenario and a sweep."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from cutpour.report import without_wall_times

#: What another x86-64 machine would pick: numpy's own choice here (SkylakeX kernels and
#: AVX-512 paths on a processor that has them), Haswell's kernels, and no AVX-512 at all.
SETTINGS = {
    "default": {},
    "haswell": {"OPENBLAS_CORETYPE": "Haswell"},
    "no-avx512": {"NPY_DISABLE_CPU_FEATURES": "X86_V4 AVX512_ICL", "PYTHONHASHSEED": "1"},
}
CLEARED = ("OPENBLAS_CORETYPE", "NPY_DISABLE_CPU_FEATURES", "PYTHONHASHSEED")


def _run(name: str, setting: str, out: Path) -> tuple[bytes, dict]:
    env = {k: v for k, v in os.environ.items() if k not in CLEARED} | SETTINGS[setting]
    done = subprocess.run([sys.executable, "-m", "cutpour.cli", name, "--out", str(out), "--no-view"], env=env,
                          capture_output=True, text=True, timeout=600)
    assert done.returncode in (0, 1), done.stderr
    return (out / "trace.jsonl").read_bytes(), without_wall_times(json.loads((out / "report.json").read_text()))


@pytest.mark.parametrize("name", ["bread_island", "pour_quarter", "pour_bowl"])
def test_the_same_run_under_every_kernel_and_simd_path(name: str, tmp_path: Path) -> None:
    runs = {setting: _run(name, setting, tmp_path / setting) for setting in SETTINGS}
    trace, report = runs["default"]
    assert report["status"] == "success" and trace.count(b"\n") > 40  # a whole run, with motions and decisions
    for setting, (other_trace, other_report) in runs.items():
        assert other_trace == trace, f"{name}: the trace differs under {setting}"
        assert other_report == report, f"{name}: the report differs under {setting}"
