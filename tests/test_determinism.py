"""A run is a function of its files and its seed, whatever BLAS kernel or SIMD path numpy
picks on the machine (docs/determinism.md): one cut and two pours, each run in this test
process (under whatever this machine and its environment pick) and in a fresh process under
another setting, write the same trace.jsonl byte for byte and the same report.json but for
its wall times. The three share out the two other settings: the cut and a pour under the one
most unlike this machine's pick, the other pour under Haswell's kernels (a run whose setting
this process runs under already is compared under the other).
benchmarks/determinism.py compares every scenario and a sweep under every setting."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest

from cutpour.running.report import without_wall_times
from shared_runs import by_scenario, scenario_run

#: What other x86-64 machines would pick, each unlike the other and unlike numpy's choice on
#: a processor with AVX-512 (SkylakeX kernels and AVX-512 paths): Haswell's kernels; and
#: Sandybridge's, with no AVX-512 path in numpy's own functions and another hash seed.
SETTINGS = {
    "haswell": {"OPENBLAS_CORETYPE": "Haswell"},
    "sandybridge-no-avx512": {"OPENBLAS_CORETYPE": "Sandybridge", "NPY_DISABLE_CPU_FEATURES": "X86_V4 AVX512_ICL",
                              "PYTHONHASHSEED": "1"},
}
CLEARED = ("OPENBLAS_CORETYPE", "NPY_DISABLE_CPU_FEATURES", "PYTHONHASHSEED")


def _files(out: Path) -> tuple[bytes, dict]:
    return (out / "trace.jsonl").read_bytes(), without_wall_times(json.loads((out / "report.json").read_text()))


def _run(name: str, setting: str, out: Path) -> tuple[bytes, dict]:
    env = {k: v for k, v in os.environ.items() if k not in CLEARED} | SETTINGS[setting]
    done = subprocess.run([sys.executable, "-m", "cutpour.faces.cli", name, "--out", str(out), "--no-view"], env=env,
                          capture_output=True, text=True, timeout=600)
    assert done.returncode in (0, 1), done.stderr
    return _files(out)


#: The setting each run is compared under.
COMPARED_UNDER = {"bread_island": "sandybridge-no-avx512", "pour_quarter": "haswell", "pour_bowl": "sandybridge-no-avx512"}


def _runs_under(setting: str) -> bool:
    return all(os.environ.get(key) == value for key, value in SETTINGS[setting].items())


@pytest.mark.parametrize("name", by_scenario(*COMPARED_UNDER))
def test_the_same_run_under_another_kernel_and_simd_path(name: str, tmp_path: Path) -> None:
    *_, here = scenario_run(name)  # the session's run of it, in this process
    trace, report = _files(here)
    assert report["status"] == "success" and trace.count(b"\n") > 40  # a whole run, with motions and decisions
    setting = COMPARED_UNDER[name]
    if _runs_under(setting):  # the session's own run is under it already: the other one
        setting = next(s for s in SETTINGS if s != setting)
    assert not _runs_under(setting)
    other_trace, other_report = _run(name, setting, tmp_path / setting)
    assert other_trace == trace, f"{name}: the trace differs under {setting}"
    assert other_report == report, f"{name}: the report differs under {setting}"

