"""``bt-run sweep`` and :func:`cutpour.sweep`: draw a sweep's cases, run them on a backend,
keep every result as it comes, and summarise how often the tree worked and why it did not.

The success rate is the fraction of cases whose ``expect`` was met, with its 95% Wilson
interval; failures are grouped by their reason (numbers in it made ``N``, so "170 mm short"
and "12 mm short" are one reason), each with its case ids; the rate is also given per bin of
each varied value.
"""

from __future__ import annotations

import io
import json
import math
import re
import statistics
import time
from collections import defaultdict
from collections.abc import Container, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from cutpour.files import arguments
from cutpour.files.sampling import draw_cases
from cutpour.files.sweep_file import load_sweep
from cutpour.running.sweep_runner import Results, pick_backend, sweep_fingerprint

__all__ = ["SweepSummary", "run_sweep", "wilson", "dry_run"]

BINS = 8


def wilson(successes: int, n: int, z: float = 1.96) -> tuple[float, float]:
    """The 95% Wilson score interval of a success rate."""
    if n == 0:
        return 0.0, 1.0
    p = successes / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return max(0.0, centre - half), min(1.0, centre + half)


def _reason_class(reason: str) -> str:
    return re.sub(r"(?<![A-Za-z_])-?\d+(\.\d+)?", "N", reason or "no reason given")


def _stats(values: list[float]) -> dict | None:
    if not values:
        return None
    return {"min": round(min(values), 4), "median": round(statistics.median(values), 4), "max": round(max(values), 4),
            "n": len(values)}


def _bins(records: list[dict], path: str) -> list[dict]:
    """The success rate per bin of a varied value: per option of a choice-like value, per
    equal-width bin of a number (each component of a point)."""
    values = [(r["values"].get(path), r["expect_met"]) for r in records if path in r["values"]]
    if not values:
        return []
    numbers = all(isinstance(v, (int, float)) and not isinstance(v, bool) for v, _ in values)
    points = all(isinstance(v, list) and v and all(isinstance(x, (int, float)) for x in v) for v, _ in values)
    rows = []
    if numbers or points:
        components = 1 if numbers else len(values[0][0])
        for c in range(components):
            xs = [(v if numbers else v[c], ok) for v, ok in values]
            low, high = min(x for x, _ in xs), max(x for x, _ in xs)
            width = (high - low) / BINS or 1.0
            counts = defaultdict(lambda: [0, 0])
            for x, ok in xs:
                k = min(int((x - low) / width), BINS - 1)
                counts[k][0] += ok
                counts[k][1] += 1
            for k in sorted(counts):
                met, n = counts[k]
                rows.append({"value": f"{path}{'' if numbers else f'[{c}]'} {low + k * width:.3g}..{low + (k + 1) * width:.3g}",
                             "cases": n, "success_rate": round(met / n, 3)})
        return rows
    counts = defaultdict(lambda: [0, 0])
    for v, ok in values:
        key = json.dumps(v, sort_keys=True)
        counts[key][0] += ok
        counts[key][1] += 1
    if len(counts) < 2:
        return []  # the same value in every case: nothing to compare
    return [{"value": f"{path} = {k if len(k) < 60 else k[:57] + '...'}", "cases": n, "success_rate": round(m / n, 3)}
            for k, (m, n) in counts.items()]


@dataclass
class SweepSummary:
    """What a sweep measured (``data`` is summary.json), and whether its ``expect`` held."""

    data: dict

    @property
    def passed(self) -> bool:
        return bool(self.data["expect"]["passed"])

    @property
    def success_rate(self) -> float:
        return self.data["success_rate"]

    def table(self) -> str:
        """The summary as text tables (rich)."""
        from rich.console import Console
        from rich.table import Table

        console = Console(file=io.StringIO(), record=True, width=120, force_terminal=False, color_system=None)
        d = self.data
        low, high = d["success_interval_95"]
        seed = f" (seed {d['seed']})" if "seed" in d else ""
        console.print(f"{d['name']}{seed}: {d['met']}/{d['cases']} cases met their expect: success rate "
                      f"{d['success_rate']:.1%} (95% interval {low:.1%} to {high:.1%}); {d['errors']} errors, "
                      f"{d['resampled']} draws resampled; {d['backend']}, {d['wall_time_s']:.0f} s")
        if d["failures"]:
            table = Table(title="failures by reason")
            for column in ("cases", "reason", "case ids"):
                table.add_column(column)
            for group in d["failures"]:
                ids = ", ".join(map(str, group["ids"][:12])) + (" ..." if len(group["ids"]) > 12 else "")
                table.add_row(str(len(group["ids"])), group["reason"], ids)
            console.print(table)
        outcomes = Table(title="outcomes (min / median / max)")
        for column in ("measure", "min", "median", "max", "cases"):
            outcomes.add_column(column)
        for name, stats in d["outcomes"].items():
            if stats:
                outcomes.add_row(name, str(stats["min"]), str(stats["median"]), str(stats["max"]), str(stats["n"]))
        console.print(outcomes)
        if d["by_value"]:
            bins = Table(title="success rate by varied value")
            for column in ("value", "cases", "success rate"):
                bins.add_column(column)
            for row in d["by_value"]:
                bins.add_row(row["value"], str(row["cases"]), f"{row['success_rate']:.0%}")
            console.print(bins)
        for check in d["expect"]["checks"]:
            console.print(f"{'ok  ' if check['passed'] else 'FAIL'} {check['check']}: expected {check['expected']}, "
                          f"got {check['actual']}")
        console.print("expect: " + ("passed" if self.passed else "NOT met"))
        return console.export_text()


def summarize(name: str, records: list[dict], expect: Any, backend: str, wall: float) -> SweepSummary:
    records = sorted(records, key=lambda r: r["id"])
    n, met = len(records), sum(1 for r in records if r["expect_met"])
    low, high = wilson(met, n)
    groups: dict[str, list[int]] = defaultdict(list)
    for r in records:
        if not r["expect_met"]:
            groups[_reason_class(r.get("reason", ""))].append(r["id"])
    rate = met / n if n else 0.0
    checks = []
    rule = getattr(expect, "success_rate", None) if expect is not None else None
    for bound in ("min", "max"):
        wanted = getattr(rule, bound, None) if rule is not None else None
        if wanted is not None:
            checks.append({"check": f"success_rate.{bound}", "expected": wanted, "actual": round(rate, 4),
                           "passed": rate >= wanted if bound == "min" else rate <= wanted})
    thickness = [t for r in records if r.get("thickness_mm") for t in r["thickness_mm"]]
    paths = list(dict.fromkeys(p for r in records for p in r["values"]))
    data = {
        "name": name, "cases": n, "met": met, "success_rate": round(rate, 4),
        "success_interval_95": [round(low, 4), round(high, 4)],
        "errors": sum(1 for r in records if r["status"] == "error"),
        "resampled": sum(r.get("resampled", 0) for r in records),
        "backend": backend, "wall_time_s": round(wall, 1),
        "failures": [{"reason": reason, "ids": ids} for reason, ids in sorted(groups.items(), key=lambda g: -len(g[1]))],
        "outcomes": {"thickness_mm": _stats(thickness),
                     "poured": _stats([r["poured"] for r in records if r.get("poured") is not None]),
                     "spilled": _stats([r["spilled"] for r in records if r.get("spilled") is not None]),
                     "sim_time_s": _stats([r["sim_time_s"] for r in records if r.get("sim_time_s") is not None]),
                     "retries": _stats([r["retries"] for r in records if r.get("retries") is not None])},
        "by_value": [row for path in paths for row in _bins(records, path)],
        "expect": {"passed": all(c["passed"] for c in checks), "checks": checks},
    }
    return SweepSummary(data)


def _specs(sweep: Any, base: dict, scenario_path: Path, kitchen: Any, folder: Path, keep: bool,
           count: int | None, skip: Container[int] = ()) -> Iterator[dict]:
    """A spec per case to run, as each is drawn (those in ``skip`` ran already: they are not
    drawn again)."""
    for c in draw_cases(sweep, base, scenario_path, kitchen, count, skip):
        yield {"id": c.id, "values": c.values, "resampled": c.resampled, "problem": c.problem,
               "scenario": c.scenario, "out": str(folder / "cases" / f"{c.id:05d}"), "keep": keep}


def results_folder(name: str, seed: int | None = None) -> Path:
    """Where a sweep's results go unless told: runs/sweeps/<name>/, or <name>_seed<N>/ for
    its cases drawn with another seed than its file's."""
    return Path("runs") / "sweeps" / (name if seed is None else f"{name}_seed{seed}")


def dry_run(reference: str, cases: int | None = None, seed: int | None = None) -> Iterator[dict]:
    """The cases a sweep would run (drawn with ``seed`` instead of the file's, when given):
    their ids, values and how often each was drawn again, each as soon as it is drawn."""
    cases = None if cases is None else arguments.case_count(cases)
    seed = None if seed is None else arguments.seed(seed)
    sweep, _, scenario_path, base, loaded = _loaded(reference, seed)
    for s in _specs(sweep, base, scenario_path, loaded.kitchen, Path("."), False, cases):
        yield {"id": s["id"], "values": s["values"], "resampled": s["resampled"], "problem": s["problem"]}


def sweep_inputs(path: Path, scenario_path: Path, loaded: Any) -> list[Path]:
    """Every file a case of the sweep may read: the sweep, its scenario, the kitchens, every
    object knowledge file and every tree file it could find (a varied value may name any of
    them), so that ``--resume`` refuses results that another version of any of them made."""
    from cutpour.language.compiler import builtin_trees_dir
    from cutpour.files.scenario import builtin_scenarios_dir, object_types

    base = scenario_path.parent
    kitchens = [base / "kitchens", builtin_scenarios_dir() / "kitchens"]
    trees = [*loaded.tree_folders, builtin_trees_dir(), loaded.tree_path.parent]
    files = {path.resolve(), scenario_path.resolve(), loaded.tree_path.resolve()}
    files |= {p.resolve() for p in object_types([base / d for d in loaded.scenario.object_dirs]).values()}
    for folder in [*kitchens, *trees]:
        if folder.is_dir():
            files |= {p.resolve() for p in folder.glob("*.yaml")}
    return sorted(files)


def _loaded(reference: str, seed: int | None) -> tuple:
    """:func:`load_sweep`, the sweep drawn with ``seed`` instead of its file's when given (a
    seed the command line would refuse is refused here too)."""
    seed = None if seed is None else arguments.seed(seed)
    sweep, path, scenario_path, base, loaded = load_sweep(reference)
    if seed is not None:
        sweep = sweep.model_copy(update={"seed": seed})
    return sweep, path, scenario_path, base, loaded


def run_sweep(reference: str, *, workers: int | None = None, ray: str | bool | None = None, resume: bool = False,
              cases: int | None = None, keep: bool = False, out: Path | None = None,
              progress: bool = False, seed: int | None = None, view: bool = True) -> SweepSummary:
    """Run a sweep (a sweep file's path or a built-in name; its cases drawn with ``seed``
    instead of the file's, when given) and return its summary; the results go to ``out``
    (default :func:`results_folder`) as they come."""
    started = time.perf_counter()
    cases = None if cases is None else arguments.case_count(cases)  # the API refuses what the CLI does
    seed = None if seed is None else arguments.seed(seed)
    workers = None if workers is None else arguments.worker_count(workers)
    sweep, path, scenario_path, base, loaded = _loaded(reference, seed)
    folder = out or results_folder(sweep.name, seed)
    count = cases or sweep.cases
    # results of another seed are other cases: never resumed into these
    fingerprint = sweep_fingerprint(*sweep_inputs(path, scenario_path, loaded),
                                    extra="" if seed is None else f"seed={seed}")
    results = Results(folder, fingerprint, count, resume)
    todo = _specs(sweep, base, scenario_path, loaded.kitchen, folder, keep, count, skip=results.done)
    backend = pick_backend(workers, ray)
    bar = _Bar(count, len(results.done)) if progress else None
    try:
        for record in backend.run(todo):
            results.add(record)
            if bar is not None:
                bar.advance(record)
    finally:
        results.close()
        if bar is not None:
            bar.stop()
    summary = summarize(sweep.name, list(results.done.values()), sweep.expect,
                        f"{backend.name} of {backend.workers}", time.perf_counter() - started)
    summary.data["seed"] = sweep.seed
    (folder / "summary.json").write_text(json.dumps(summary.data, indent=2) + "\n")
    if view:
        from cutpour.faces.view import write_sweep_page

        write_sweep_page(folder)
    return summary


class _Bar:
    def __init__(self, total: int, done: int):
        from rich.progress import BarColumn, MofNCompleteColumn, Progress, TextColumn, TimeRemainingColumn

        self.met = 0
        self.progress = Progress(TextColumn("{task.description}"), BarColumn(), MofNCompleteColumn(),
                                 TimeRemainingColumn(), transient=True)
        self.task = self.progress.add_task("cases", total=total, completed=done)
        self.progress.start()

    def advance(self, record: dict) -> None:
        self.met += bool(record.get("expect_met"))
        self.progress.update(self.task, advance=1, description=f"cases ({self.met} met)")

    def stop(self) -> None:
        self.progress.stop()
