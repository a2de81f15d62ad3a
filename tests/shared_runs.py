"""Each built-in scenario runs once per test session (per worker): the checks that need a run
of it share that one. Tests that use a scenario's run are grouped onto one worker by
``pytest.mark.xdist_group(<scenario>)`` (``--dist loadgroup``), so no run happens twice."""

from __future__ import annotations

import tempfile
from functools import lru_cache
from pathlib import Path
from typing import Any

import pytest

from cutpour.running.report import Report
from cutpour.running.scenario_run import RunOptions, run_scenario
from cutpour.files.scenario import LoadedScenario, builtin_scenarios_dir

__all__ = ["SCENARIOS", "scenario_run", "by_scenario", "MODELS", "SMALL", "small_sweep"]

SCENARIOS = sorted(builtin_scenarios_dir().glob("*.yaml")) + sorted((builtin_scenarios_dir() / "faults").glob("*.yaml"))
_OUT = Path(tempfile.mkdtemp(prefix="cutpour-runs-"))


#: The kinematic models each run built (the world's and the planner's), by scenario.
MODELS: dict[str, list] = {}


@lru_cache(maxsize=None)
def scenario_run(name: str) -> tuple[Report, list[dict], LoadedScenario, Path]:
    """The one run of built-in scenario ``name``: its report, trace, loaded scenario and the
    folder its files were written to; the models it built go to MODELS."""
    from cutpour.kinematics import RobotModel

    out = _OUT / name
    original = RobotModel.__dict__["pr2"]
    built: list = []

    def recording(cls, *args, **kwargs):  # noqa: ANN001, ANN202
        model = original.__func__(cls, *args, **kwargs)
        built.append(model)
        return model

    RobotModel.pr2 = classmethod(recording)
    try:
        report, trace, loaded = run_scenario(name, RunOptions(out=out))
    finally:
        RobotModel.pr2 = original
    MODELS[name] = built
    return report, trace, loaded, out


def by_scenario(*names: str) -> list:
    """Parameters for ``names``, each grouped with the other tests of its scenario's run."""
    return [pytest.param(name, marks=pytest.mark.xdist_group(name), id=name) for name in names]


#: A sweep of four short cases (a weisswurst cut, a slip now and then): the sweep tests'.
SMALL = """name: small
doc: weisswurst_island with the sausage and its knife moved about a little, and a slip now and then.
scenario: weisswurst_island
cases: 4
seed: 11
vary:
  objects.weisswurst.at: {uniform: [[-0.94, 0.86], [-0.90, 0.90]]}
  objects.weisswurst.yaw_deg: {uniform: [-10, 10]}
  seed: {integers: [0, 1000]}
  faults: {choice: [[], [{kind: slip, object: knife, at: {node: slice_down, start: 2}}]]}
expect: {success_rate: {min: 0.5}}
"""


@lru_cache(maxsize=None)
def small_sweep() -> tuple[Any, Path]:
    """The one run of SMALL on the process pool, with --keep (each case's trace and page): its
    summary and folder. Tests that use it are in the ``sweeps`` xdist group."""
    from cutpour.running.sweeping import run_sweep

    path = _OUT / "small.yaml"
    path.write_text(SMALL)
    summary = run_sweep(str(path), workers=2, keep=True, out=_OUT / "sweeps" / "small")
    return summary, _OUT / "sweeps" / "small"
