"""The Python API: :func:`run` one scenario, :func:`sweep` many cases of one. The command line
is built on the same two functions.

    >>> import cutpour
    >>> report = cutpour.run("bread_island", seed=3)            # a name, a path, or a dict
    >>> report.status, len(report.outcome["slices"]), report.expect["passed"]
    >>> summary = cutpour.sweep("cut_island", workers=2, cases=20)
    >>> summary.success_rate, summary.data["failures"][:3]
"""

from __future__ import annotations

import tempfile
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import yaml

__all__ = ["run", "sweep"]


def run(scenario: str | Path | Mapping[str, Any], **overrides: Any) -> Any:
    """Run a scenario and return its :class:`~cutpour.running.report.Report` (``status``, ``outcome``,
    ``failures``, ``retries``, ``expect``...). ``scenario`` is a built-in name, a path, or the
    scenario as a mapping (relative paths in it are taken from the working folder);
    ``overrides`` are :class:`~cutpour.running.scenario_run.RunOptions` fields: ``seed``, ``out``,
    ``max_seconds``, ``record``, ``gui``, ``object_dirs``, ``trace``. Raises
    :class:`~cutpour.files.diagnostics.InputErrors` when a file is wrong, an
    :class:`~cutpour.errors.InputError` for an argument the command line would refuse too (a
    negative seed, a budget that is no finite number above 0), and, when Ctrl-C or SIGTERM
    stops the run, :class:`~cutpour.running.scenario_run.RunInterrupted` (a KeyboardInterrupt) whose
    ``report`` is the run's so far (status ``interrupted``), its files written."""
    from cutpour.running.scenario_run import RunOptions, run_scenario

    for key in ("out", "record"):  # paths given as text, as a notebook would
        if isinstance(overrides.get(key), str):
            overrides[key] = Path(overrides[key])
    options = RunOptions(**overrides)
    if isinstance(scenario, Mapping):
        scenario = _words_for_booleans(scenario)
        with tempfile.TemporaryDirectory(dir=Path.cwd()) as folder:
            path = Path(folder) / f"{scenario.get('name', 'scenario')}.yaml"
            path.write_text(yaml.safe_dump(dict(scenario), sort_keys=False))
            return run_scenario(str(path), options)[0]
    return run_scenario(str(scenario), options)[0]


def _words_for_booleans(node: Any) -> Any:
    """A scenario read with a YAML 1.1 loader (``yaml.safe_load``) has ``on: island`` as the key
    ``True``: give such keys back their words (``on``, ``off``), as cutpour reads them."""
    if isinstance(node, Mapping):
        return {({True: "on", False: "off"}[k] if isinstance(k, bool) else k): _words_for_booleans(v)
                for k, v in node.items()}
    if isinstance(node, list):
        return [_words_for_booleans(v) for v in node]
    return node


def sweep(path: str | Path, *, workers: int | None = None, ray: str | bool | None = None, resume: bool = False,
          cases: int | None = None, keep: bool = False, out: str | Path | None = None, seed: int | None = None) -> Any:
    """Run a sweep (a file or a built-in name; its cases drawn with ``seed`` instead of the
    file's, when given) and return its
    :class:`~cutpour.running.sweeping.SweepSummary` (``success_rate``, ``passed``, ``data``: what
    summary.json holds, ``table()``). ``ray=True`` starts a local Ray cluster, ``ray="host:port"``
    uses an existing one; otherwise a local process pool of ``workers`` (default: the cores)."""
    from cutpour.running.sweeping import run_sweep

    return run_sweep(str(path), workers=workers, ray=ray, resume=resume, cases=cases, keep=keep,
                     out=Path(out) if out is not None else None, seed=seed)
