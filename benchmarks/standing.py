#!/usr/bin/env python3
"""Where-to-stand benchmark: the wall time of the resolvers that may place the robot elsewhere
(resolve_cut and resolve_pour with ``move``), on the first cases of the contract sweeps, the
world as each case builds it. Measured, never asserted.

    python benchmarks/standing.py [--cases 40] [--seed N] [--json benchmarks/results/standing.json] [SWEEP ...]

Each case is run only until its resolvers have ticked (a fraction of a simulated second);
every call of a resolver that may move is timed, whether it finds a place or fails. A resolver
that thinks over ticks in a run is made to think within its first tick here, so that its wall
time is its own (no physics between its steps); its planning steps are counted too (where the
code counts them). The same file runs an older commit's cutpour, side by side:
``path/to/old/.venv/bin/python benchmarks/standing.py``.
"""

from __future__ import annotations

import argparse
import json
import statistics
import tempfile
import time
from pathlib import Path

import yaml

from cutpour.nodes.cutting import ResolveCut
from cutpour.nodes.pouring import ResolvePour

try:
    from cutpour.running.scenario_run import RunOptions, run_scenario
    from cutpour.running.sweeping import _loaded, _specs
except ImportError:  # an older layout
    from cutpour.scenario_run import RunOptions, run_scenario
    from cutpour.sweeping import _loaded, _specs
try:
    from cutpour.kinematics.steps import counting
except ImportError:  # from before planning was counted in steps
    counting = None

#: Long enough for the resolvers at the start of a tree, too short for any motion (s simulated).
RESOLVE_ONLY_S = 0.05


def _timed(cls: type, calls: list[dict]) -> None:
    resolve = cls.resolve
    cls.THINKS_WITHIN_A_TICK = True

    def timed(self) -> None:
        if not self.value("move"):
            return resolve(self)
        steps = [0]

        def meter() -> None:
            steps[0] += 1

        started = time.perf_counter()
        found = False
        try:
            if counting is None:
                resolve(self)
            else:
                with counting(meter):
                    resolve(self)
            found = True
        finally:
            calls.append({"node": cls.NODE_TYPE, "wall_s": time.perf_counter() - started, "found": found,
                          "steps": steps[0]})

    cls.resolve = timed


def _summary(walls: list[float], steps: list[int] | None = None) -> dict:
    if not walls:
        return {"calls": 0}
    ordered = sorted(walls)
    found = {"calls": len(walls), "mean_s": round(statistics.fmean(walls), 3),
             "p95_s": round(ordered[min(len(ordered) - 1, int(0.95 * len(ordered)))], 3),
             "max_s": round(ordered[-1], 3)}
    if steps and any(steps):
        ordered = sorted(steps)
        found.update(mean_steps=round(statistics.fmean(steps)), p95_steps=ordered[min(len(ordered) - 1,
                                                                                     int(0.95 * len(ordered)))])
    return found


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("sweeps", nargs="*", default=["cut_island", "cut_sink", "pour_island", "pour_sink"])
    parser.add_argument("--cases", type=int, default=40)
    parser.add_argument("--seed", type=int, help="draw the cases with this seed instead of the sweep's (to develop on)")
    parser.add_argument("--json", type=Path)
    args = parser.parse_args()
    calls: list[dict] = []
    _timed(ResolveCut, calls)
    _timed(ResolvePour, calls)
    rows = {}
    for name in args.sweeps:
        sweep, _, scenario_path, base, loaded = _loaded(name, args.seed)
        first = len(calls)
        with tempfile.TemporaryDirectory() as folder:
            for spec in _specs(sweep, base, scenario_path, loaded.kitchen, Path(folder), False, args.cases):
                path = Path(folder) / f"case{spec['id']}.yaml"
                path.write_text(yaml.safe_dump(json.loads(json.dumps(spec["scenario"])), sort_keys=False))
                run_scenario(str(path), RunOptions(out=Path(folder) / f"out{spec['id']}", max_seconds=RESOLVE_ONLY_S))
        mine = calls[first:]
        rows[name] = {"all": _summary([c["wall_s"] for c in mine], [c["steps"] for c in mine]),
                      "found": _summary([c["wall_s"] for c in mine if c["found"]]),
                      "none": _summary([c["wall_s"] for c in mine if not c["found"]])}
    print("| sweep (first cases) | resolver calls | mean s | p95 s | max s | found a place | mean s when found | "
          "mean s when none | mean steps | p95 steps |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for name, r in rows.items():
        a, f, n = r["all"], r["found"], r["none"]
        print(f"| {name} ({args.cases}) | {a['calls']} | {a.get('mean_s', '-')} | {a.get('p95_s', '-')} | "
              f"{a.get('max_s', '-')} | {f['calls']} | {f.get('mean_s', '-')} | {n.get('mean_s', '-')} | "
              f"{a.get('mean_steps', '-')} | {a.get('p95_steps', '-')} |")
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps({"cases": args.cases, "sweeps": rows}, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
