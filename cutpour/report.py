"""What a run did, measured from the simulation: outcome, failures and how they were
recovered, the scenario's ``expect`` checks, and the files report.json and trace.jsonl."""

from __future__ import annotations

import json
import re
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from .scenario import Expect

__all__ = ["Report", "check_expect", "failures_from_trace", "summary_table"]

_RECOVERERS = {"retry": "retry", "fallback": "fallback", "recover": "recover"}


@dataclass
class Report:
    scenario: str
    status: str
    seed: int
    sim_time_s: float
    wall_time_s: float
    ticks: int
    retries: int
    expect: dict
    outcome: dict
    failures: list[dict] = field(default_factory=list)
    faults: list[dict] = field(default_factory=list)  # what the scenario's faults did, and when
    error: dict | None = None  # status error: the node (or None: the world), the exception and its message

    def to_json(self) -> dict:
        return {
            "scenario": self.scenario, "status": self.status, "seed": self.seed,
            "sim_time_s": round(self.sim_time_s, 3), "wall_time_s": round(self.wall_time_s, 3),
            "ticks": self.ticks, "retries": self.retries, "expect": self.expect, "outcome": self.outcome,
            "failures": self.failures, "faults": self.faults,
            **({"error": self.error} if self.error is not None else {}),
        }

    def write(self, folder: Path, trace: list[dict]) -> None:
        folder.mkdir(parents=True, exist_ok=True)
        (folder / "report.json").write_text(json.dumps(self.to_json(), indent=2) + "\n")
        with (folder / "trace.jsonl").open("w") as out:
            for event in trace:
                out.write(json.dumps(event) + "\n")


def _type_of(path: str) -> str:
    return re.sub(r"#\d+$", "", path.rsplit("/", 1)[-1])


def failures_from_trace(trace: list[dict], node_types: dict[str, str], leaves: set[str],
                        conditions: set[str] = frozenset()) -> list[dict]:
    """Every leaf that failed (and every timeout that stopped a child stuck running), when, why,
    and which decorator or fallback recovered it (the nearest one above it that later
    succeeded), or None when nothing did. A ``conditions`` leaf whose "no" was taken up is
    not listed: it chose a branch."""
    failures = []
    for i, event in enumerate(trace):
        node = event["node"]
        timed_out = node_types.get(node) == "timeout" and event["message"].startswith("timed out")
        if event["status"] != "FAILURE" or (node not in leaves and not timed_out):
            continue
        recovered_by = None
        parts = node.split("/")
        for depth in range(len(parts) - 1, 0, -1):
            ancestor = "/".join(parts[:depth])
            kind = node_types.get(ancestor)
            if kind not in _RECOVERERS:
                continue
            later = [e for e in trace[i + 1:] if e["node"] == ancestor and e["status"] in ("SUCCESS", "FAILURE")]
            if later and later[0]["status"] == "SUCCESS":
                recovered_by = _RECOVERERS[kind]
                break
        if node in conditions and recovered_by is not None:
            continue  # a condition that chose a branch (or showed what to recover), not a failure
        failures.append({"node": _type_of(node), "path": node, "reason": event["message"],
                         "sim_time_s": event["sim_time_s"], "recovered_by": recovered_by})
    return failures


def _range_checks(name: str, spec: Any, lowest: float | None, highest: float | None = None) -> list[dict]:
    """``spec.min`` checked against ``lowest``, ``spec.max`` against ``highest`` (default: the
    same value), for the bounds ``spec`` has."""
    checks = []
    if spec is None:
        return checks
    for bound, value in (("min", lowest), ("max", lowest if highest is None else highest)):
        expected = getattr(spec, bound, None)
        if expected is None:
            continue
        passed = value is not None and (value >= expected if bound == "min" else value <= expected)
        checks.append({"check": f"{name}.{bound}", "expected": expected,
                       "actual": None if value is None else round(value, 4), "passed": bool(passed)})
    return checks


def check_expect(expect: Expect | None, status: str, outcome: dict, retries: int, sim_time_s: float) -> dict:
    """The expect block's checks against what happened."""
    if expect is None:
        return {"passed": status == "success", "checks": [
            {"check": "status", "expected": "success", "actual": status, "passed": status == "success"}]}
    checks = []
    if expect.status is not None:
        checks.append({"check": "status", "expected": expect.status, "actual": status,
                       "passed": status == expect.status})
    slices = outcome.get("slices", [])
    checks += _range_checks("slices", expect.slices, float(len(slices)))
    thick = [s["thickness_m"] * 1000 for s in slices]  # every slice: the thinnest and the thickest
    checks += _range_checks("thickness_mm", expect.thickness_mm, min(thick, default=None), max(thick, default=None))
    pours = outcome.get("pours", [])
    checks += _range_checks("poured", expect.poured, min((p["in_target"] for p in pours), default=None))
    checks += _range_checks("spilled", expect.spilled, max((p["spilled"] for p in pours), default=None))
    checks += _range_checks("retries", expect.retries, float(retries))
    checks += _range_checks("sim_time_s", expect.sim_time_s, sim_time_s)
    return {"passed": all(c["passed"] for c in checks), "checks": checks}


def summary_table(report: Report) -> str:
    """The end-of-run summary: outcome, failures, checks."""
    lines = [f"{report.scenario}: {report.status} in {report.sim_time_s:.1f} s simulated, "
             f"{report.wall_time_s:.1f} s wall, {report.ticks} ticks, {report.retries} retries"]
    slices = report.outcome.get("slices", [])
    if slices:
        mm = [s["thickness_m"] * 1000 for s in slices]
        lines.append(f"  slices: {len(slices)}, {min(mm):.1f} to {max(mm):.1f} mm "
                     f"(mean {sum(mm) / len(mm):.1f} mm)")
    for failure in report.failures:
        by = f"recovered by {failure['recovered_by']}" if failure["recovered_by"] else "not recovered"
        lines.append(f"  failure at {failure['sim_time_s']:.1f} s, {failure['node']}: {failure['reason']} ({by})")
    for check in report.expect["checks"]:
        mark = "ok  " if check["passed"] else "FAIL"
        lines.append(f"  {mark} {check['check']}: expected {check['expected']}, got {check['actual']}")
    lines.append("expect: " + ("passed" if report.expect["passed"] else "NOT met"))
    return "\n".join(lines)
