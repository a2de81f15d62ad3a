"""What a run did, measured from the simulation: outcome, failures and how they were
recovered, the scenario's ``expect`` checks, and the files report.json and trace.jsonl."""

from __future__ import annotations

import json
import re
from dataclasses import dataclass, field
from functools import lru_cache
from pathlib import Path
from typing import Any

from cutpour.files.scenario import Expect
from cutpour.plans import Amount

__all__ = ["Report", "TraceFile", "TreeShape", "check_expect", "clearance_report", "count_retries", "failures_from_trace", "summary_table", "thinking_report", "with_asked", "without_wall_times", "RECOVERERS",
           "ABSORBERS"]

#: What takes a failure up and goes on (another try, another branch), and what turns it into
#: a success: the failure's ``recovered_by`` and ``absorbed_by``.
RECOVERERS = ("retry", "recover", "fallback")
ABSORBERS = ("inverter", "force_success")


#: The distributions whose versions decide a run's numbers (docs/determinism.md): a run is
#: the same on another machine with the same versions of these.
RUN_DEPENDENCIES = ("cutpour", "numpy", "pin", "coal", "pybullet", "daqp", "osqp", "qpsolvers", "py_trees", "ompl",
                    "shapely", "pydantic", "PyYAML")


@lru_cache(maxsize=1)
def dependency_versions() -> dict[str, str]:
    """Python's version and each of RUN_DEPENDENCIES' installed versions (report.json's ``versions``)."""
    import platform
    from importlib import metadata

    found = {"python": platform.python_version()}
    for name in RUN_DEPENDENCIES:
        try:
            found[name] = metadata.version(name)
        except metadata.PackageNotFoundError:
            found[name] = "not installed"
    return found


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
    clearance: dict | None = None  # the least clearance of the run and of each motion leaf (clearance_report)
    stopped_by: str | None = None  # status interrupted: the signal that stopped the run (SIGINT, SIGTERM)
    thinking: dict | None = None  # what the leaves' planning cost, in all and by leaf (thinking_report)

    def to_json(self) -> dict:
        return {
            "scenario": self.scenario, "status": self.status, "seed": self.seed,
            "sim_time_s": round(self.sim_time_s, 3), "wall_time_s": round(self.wall_time_s, 3),
            "ticks": self.ticks, "retries": self.retries, "expect": self.expect, "outcome": self.outcome,
            "failures": self.failures, "faults": self.faults,
            **({"clearance": self.clearance} if self.clearance is not None else {}),
            **({"thinking": self.thinking} if self.thinking is not None else {}),
            **({"error": self.error} if self.error is not None else {}),
            **({"stopped_by": self.stopped_by} if self.stopped_by is not None else {}),
            "versions": dependency_versions(),
        }

    def write(self, folder: Path, trace: list[dict] | None) -> None:
        """report.json, and trace.jsonl when there is a ``trace`` to write."""
        folder.mkdir(parents=True, exist_ok=True)
        (folder / "report.json").write_text(json.dumps(self.to_json(), indent=2) + "\n")
        if trace is None:
            return
        with (folder / "trace.jsonl").open("w") as out:
            for event in trace:
                out.write(json.dumps(event) + "\n")


def thinking_report(thought: dict, tick_s: float) -> dict:
    """The run's thinking (cutpour.planning.thinking), in all and by leaf (its path): steps
    taken, the most in one tick, ticks a leaf waited for its planner (RUNNING while it
    thought, ``tick_s`` each: ``waited_s`` in all), and wall time."""
    by_node = {node: {"steps": cost.steps, "most_in_a_tick": cost.most_in_a_tick, "ticks_waited": cost.ticks_waited,
                      "wall_s": round(cost.wall_s, 4)} for node, cost in thought.items()}
    waited = sum(n["ticks_waited"] for n in by_node.values())
    return {"steps": sum(n["steps"] for n in by_node.values()), "ticks_waited": waited,
            "waited_s": round(waited * tick_s, 3),
            "wall_s": round(sum(cost.wall_s for cost in thought.values()), 4),
            "by_node": by_node}


def without_wall_times(value: Any) -> Any:
    """A report (or a sweep's case record), as JSON data, with every ``wall_*`` key dropped at
    any depth: what must be the same for two runs of the same files and seed, on any machine
    (docs/determinism.md)."""
    if isinstance(value, dict):
        return {k: without_wall_times(v) for k, v in value.items() if not k.startswith("wall_")}
    if isinstance(value, list):
        return [without_wall_times(v) for v in value]
    return value


class TraceFile:
    """trace.jsonl written as the run goes: each tick's events are on disk when the tick ends
    (``flush``), so that a run stopped outright, even by SIGKILL, leaves what it did. The
    events are those of ``trace``, the list the tick loop appends to."""

    def __init__(self, path: Path, trace: list[dict]):
        self.path, self.trace, self.written = path, trace, 0
        self._out = path.open("w")

    def flush(self) -> None:
        if self._out.closed:
            return
        new = self.trace[self.written:]
        self._out.write("".join(json.dumps(event) + "\n" for event in new))
        self.written += len(new)
        self._out.flush()

    def close(self) -> None:
        self.flush()
        self._out.close()


def _type_of(path: str) -> str:
    return re.sub(r"#\d+$", "", path.rsplit("/", 1)[-1])


@dataclass(frozen=True)
class TreeShape:
    """What the report needs of a compiled tree: each node's type, parent and children (by
    name), and which leaves are conditions."""

    types: dict[str, str]
    labels: dict[str, str]  # its `name:`, else its type
    parent: dict[str, str]
    children: dict[str, tuple[str, ...]]
    conditions: frozenset[str]

    @classmethod
    def of(cls, root: Any) -> "TreeShape":
        types, labels, parent, children, conditions = {}, {}, {}, {}, set()
        for behaviour in root.iterate():
            info = getattr(behaviour, "cutpour", None)
            types[behaviour.name] = info.type if info is not None else type(behaviour).__name__
            labels[behaviour.name] = info.label if info is not None else _type_of(behaviour.name)
            kids = tuple(c.name for c in getattr(behaviour, "children", []))
            children[behaviour.name] = kids
            for kid in kids:
                parent[kid] = behaviour.name
            if getattr(behaviour, "CONDITION", False):
                conditions.add(behaviour.name)
        return cls(types, labels, parent, children, frozenset(conditions))


def failures_from_trace(trace: list[dict], shape: TreeShape) -> list[dict]:
    """Every failure in the run, in the order it happened: every time a leaf failed, and every
    time a decorator or composite failed by itself (a timeout, a for_each over no list, a
    force_failure, an inverted success), each with its reason and what became of it:
    ``recovered_by`` the retry, recover or fallback that went on after it, or ``absorbed_by``
    the inverter or force_success that made it a success, or neither (it failed its way up to
    the root). A condition's "no" that something took up chose a branch: not listed."""
    failed_at: dict[tuple[int, str], list[int]] = {}  # (tick, node) -> seqs of its FAILURE events
    for event in trace:
        if event["status"] == "FAILURE":
            failed_at.setdefault((event["tick"], event["node"]), []).append(event["seq"])

    def failed_after(node: str, tick: int, seq: int) -> bool:
        return any(s > seq for s in failed_at.get((tick, node), ()))

    failures = []
    for event in trace:
        node, tick, seq = event["node"], event["tick"], event["seq"]
        if event["status"] != "FAILURE":
            continue
        kids = shape.children.get(node, ())
        if kids and any(s < seq for kid in kids for s in failed_at.get((tick, kid), ())):
            continue  # failed because a child did: that child's failure is the one listed
        recovered_by = absorbed_by = None
        ancestor = shape.parent.get(node)
        while ancestor is not None and failed_after(ancestor, tick, seq):
            ancestor = shape.parent.get(ancestor)
        if ancestor is not None:  # the first one up that did not fail with it took it up
            kind = shape.types.get(ancestor, "")
            if kind in ABSORBERS:
                absorbed_by = kind
            else:
                recovered_by = kind
        if node in shape.conditions and (recovered_by or absorbed_by):
            continue
        failures.append({"node": shape.labels.get(node, _type_of(node)), "type": shape.types.get(node, _type_of(node)),
                         "path": node, "reason": event["message"],
                         "sim_time_s": event["sim_time_s"], "recovered_by": recovered_by,
                         "absorbed_by": absorbed_by})
    return failures


def count_retries(root: Any) -> int:
    """How many times a ``retry`` or a ``recover`` ran its child again, over the whole run."""
    return sum(getattr(b, "reruns", 0) for b in root.iterate())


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


def with_asked(pours: list[dict], trace: list[dict]) -> list[dict]:
    """The world's pours, each with what its tree asked (``asked``: a fraction of the source's
    beads, as the tilt of the plan from that source into that target recorded it in the trace,
    the last one when a tree tilted it again; a source whose beads went mostly elsewhere, the
    last tilt of that source; 1 when none did) and how far off it came (``error``: what
    reached the target less what was asked, as a fraction)."""
    by_plan: dict[tuple[str, str | None], Any] = {}
    by_source: dict[str, Any] = {}
    for event in trace:
        data = event.get("data") or {}
        if "asked" in data and "source" in data:
            by_plan[data["source"], data.get("target")] = by_source[data["source"]] = data["asked"]
    out = []
    for pour in pours:
        asked = by_plan.get((pour["source"], pour["target"]), by_source.get(pour["source"], 1.0))
        fraction = Amount.of(asked).fraction_of(pour["particles"])
        out.append({**pour, "asked": round(fraction, 4), "error": round(pour["in_target"] - fraction, 4)})
    return out


def _amount_check(spec: Any, pours: list[dict]) -> dict:
    """``amount.within``: every pour's error (what arrived less what was asked) within the
    tolerance, as a fraction of its source's beads or in beads, whichever is more."""
    worst = None
    passed = bool(pours)
    for pour in pours:
        allowed = max(spec.within, spec.or_beads / pour["particles"])
        if abs(pour["error"]) > allowed + 1e-9:
            passed = False
        if worst is None or abs(pour["error"]) > abs(worst):
            worst = pour["error"]
    return {"check": "amount.within", "expected": f"{spec.within} or {spec.or_beads} beads",
            "actual": None if worst is None else round(worst, 4), "passed": passed}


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
    checks += _range_checks("poured", expect.poured, min((p["in_target"] for p in pours), default=None),
                            max((p["in_target"] for p in pours), default=None))
    checks += _range_checks("spilled", expect.spilled, max((p["spilled"] for p in pours), default=None))
    if expect.amount is not None:
        checks.append(_amount_check(expect.amount, pours))
    checks += _range_checks("retries", expect.retries, float(retries))
    checks += _range_checks("sim_time_s", expect.sim_time_s, sim_time_s)
    return {"passed": all(c["passed"] for c in checks), "checks": checks}


def clearance_report(least: dict[str, tuple[float, str, str]], range_m: float) -> dict:
    """report.json's ``clearance``: per motion leaf (by path) that moved, the least clearance
    (m) of the robot and what it held to anything it might not touch, and between what; and
    the run's least. ``least_m`` is null where nothing came within ``range_m``."""

    def entry(value: tuple[float, str, str] | None) -> dict:
        if value is None or not value[1]:
            return {"least_m": None, "between": None}
        return {"least_m": round(value[0], 4), "between": [value[1], value[2]]}

    motions = {node: entry(value) for node, value in least.items()}
    found = [(v[0], node) for node, v in least.items() if v[1]]
    worst = min(found) if found else None
    return {"least_m": round(worst[0], 4) if worst else None,
            "between": entry(least[worst[1]])["between"] if worst else None,
            "node": worst[1] if worst else None, "range_m": range_m, "motions": motions}


def summary_table(report: Report) -> str:
    """The end-of-run summary: outcome, failures, checks."""
    lines = [f"{report.scenario}: {report.status} in {report.sim_time_s:.1f} s simulated, "
             f"{report.wall_time_s:.1f} s wall, {report.ticks} ticks, {report.retries} retries"]
    slices = report.outcome.get("slices", [])
    if slices:
        mm = [s["thickness_m"] * 1000 for s in slices]
        lines.append(f"  slices: {len(slices)}, {min(mm):.1f} to {max(mm):.1f} mm "
                     f"(mean {sum(mm) / len(mm):.1f} mm)")
    thinking = report.thinking or {}
    if thinking.get("steps"):
        lines.append(f"  thinking: {thinking['steps']} steps; {thinking['waited_s']:.1f} s ({thinking['ticks_waited']} "
                     "ticks) spent waiting for a plan")
    for failure in report.failures:
        by = (f"recovered by {failure['recovered_by']}" if failure["recovered_by"]
              else f"absorbed by {failure['absorbed_by']}" if failure.get("absorbed_by") else "not recovered")
        lines.append(f"  failure at {failure['sim_time_s']:.1f} s, {failure['node']}: {failure['reason']} ({by})")
    clearance = report.clearance or {}
    if clearance.get("least_m") is not None:
        a, b = clearance["between"]
        lines.append(f"  least clearance {clearance['least_m'] * 1000:.1f} mm ({a} to {b}, "
                     f"in {clearance['node'].rsplit('/', 1)[-1]})")
    elif clearance:
        lines.append(f"  least clearance: nothing came within {clearance['range_m'] * 1000:.0f} mm")
    for check in report.expect["checks"]:
        mark = "ok  " if check["passed"] else "FAIL"
        lines.append(f"  {mark} {check['check']}: expected {check['expected']}, got {check['actual']}")
    lines.append("expect: " + ("passed" if report.expect["passed"] else "NOT met"))
    return "\n".join(lines)
