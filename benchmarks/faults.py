#!/usr/bin/env python3
"""Fault benchmark: every scenario of scenarios/faults/ over many seeds, the fault's timing and
the objects' placement varied by the seed; per fault kind, how often the task recovered (met
its expect block) and the simulated time a recovery cost (against the same variant without
its faults). Measured, never asserted.

    python benchmarks/faults.py [--seeds 20] [--jobs 2] [--json benchmarks/results/faults.json] [NAME ...]

A seed moves each object by up to 2 cm (and turns it by up to 5 degrees), and moves the
fault: a slip, a tough crust or a locked arm strikes at another slice (the 1st to the 8th
start of its node), a displacement sooner or later in the motion, noise draws other samples.
"""

from __future__ import annotations

import argparse
import copy
import json
import statistics
import sys
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np
import yaml

ROOT = Path(__file__).resolve().parents[1]
FAULTS = ROOT / "scenarios" / "faults"


def variant(scenario: dict, seed: int) -> dict:
    """The scenario moved about by ``seed`` (seed 0: as written)."""
    data = copy.deepcopy(scenario)
    data["seed"] = seed
    if seed == 0:
        return data
    rng = np.random.default_rng(seed)
    for placed in data["objects"].values():
        placed["at"] = [round(v + float(rng.uniform(-0.02, 0.02)), 4) for v in placed["at"]]
        placed["yaw_deg"] = round(placed.get("yaw_deg", 0.0) + float(rng.uniform(-5.0, 5.0)), 2)
    for fault in data.get("faults", []):
        at = fault.get("at")
        if not at:
            continue
        if at.get("node") in ("slice_down", "approach") and fault["kind"] in ("slip", "tough", "unreachable"):
            at["start"] = int(rng.integers(1, 9))
        if "after_s" in at:
            at["after_s"] = round(float(rng.uniform(0.5, 1.5)) * at["after_s"], 3)
    return data


def run_one(job: tuple[str, dict, int]) -> dict:
    """One variant, with its faults and without them."""
    from cutpour.scenario_run import RunOptions, run_scenario

    name, scenario, seed = job
    data = variant(scenario, seed)
    rows = {}
    with tempfile.TemporaryDirectory() as folder:
        for label, faults in (("faulty", data.get("faults", [])), ("clean", [])):
            text = dict(data, faults=faults, name=f"{name}_{seed}_{label}")
            if not faults:
                text.pop("expect", None)  # the clean run is the reference for the time, not judged
            path = Path(folder) / f"{label}.yaml"
            path.write_text(yaml.safe_dump(text, sort_keys=False))
            started = time.perf_counter()
            report, _, _ = run_scenario(str(path), RunOptions(out=Path(folder) / label))
            rows[label] = {"status": report.status, "passed": bool(report.expect.get("passed", True)),
                           "sim_time_s": report.sim_time_s, "wall_s": time.perf_counter() - started,
                           "retries": report.retries, "faults": report.faults,
                           "failures": [(f["node"], f["reason"], f["recovered_by"]) for f in report.failures]}
    faulty, clean = rows["faulty"], rows["clean"]
    return {"scenario": name, "seed": seed, "kinds": sorted({f["kind"] for f in scenario.get("faults", [])}),
            "expects_failure": (scenario.get("expect") or {}).get("status") == "failure",
            "recovered": faulty["passed"], "status": faulty["status"], "retries": faulty["retries"],
            "struck": [f for f in faulty["faults"] if f["what"] != "never struck"] != [],
            "extra_sim_s": round(faulty["sim_time_s"] - clean["sim_time_s"], 2),
            "clean_status": clean["status"], "wall_s": round(faulty["wall_s"], 2),
            "unrecovered": [f for f in faulty["failures"] if f[2] is None]}


def _load(path: Path) -> dict:
    """A scenario as plain data, read as cutpour reads it (YAML 1.2: `on:` is a key, not True)."""
    from cutpour.yamlsource import load_yaml

    return json.loads(json.dumps(load_yaml(path)))


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("names", nargs="*", help="fault scenario names (default: every one in scenarios/faults/)")
    parser.add_argument("--seeds", type=int, default=20)
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--json", type=Path)
    args = parser.parse_args()
    names = args.names or sorted(p.stem for p in FAULTS.glob("*.yaml"))
    jobs = [(name, _load(FAULTS / f"{name}.yaml"), seed) for name in names for seed in range(args.seeds)]
    with ProcessPoolExecutor(max_workers=args.jobs) as pool:
        results = list(pool.map(run_one, jobs))
    by_scenario: dict[str, list[dict]] = {}
    for result in results:
        by_scenario.setdefault(result["scenario"], []).append(result)
    print("| scenario | fault | runs | struck | recovered (expect met) | retries (mean) | extra sim s (median) |"
          " clean runs that succeeded |")
    print("|---|---|---|---|---|---|---|---|")
    summary = {}
    for name, rows in by_scenario.items():
        n = len(rows)
        ok = sum(r["recovered"] for r in rows)
        extra = [r["extra_sim_s"] for r in rows if r["recovered"] and r["status"] == "success"]
        summary[name] = {
            "kinds": rows[0]["kinds"], "runs": n, "struck": sum(r["struck"] for r in rows), "recovered": ok,
            "recovery_rate": round(ok / n, 3), "retries_mean": round(statistics.mean(r["retries"] for r in rows), 2),
            "extra_sim_s_median": round(statistics.median(extra), 2) if extra else None,
            "clean_success": sum(r["clean_status"] == "success" for r in rows),
            "expects_failure": rows[0]["expects_failure"],
            "not_recovered": [{"seed": r["seed"], "status": r["status"], "unrecovered": r["unrecovered"]}
                              for r in rows if not r["recovered"]],
        }
        s = summary[name]
        what = ("failure reported" if s["expects_failure"] else "recovered")
        print(f"| {name} | {', '.join(s['kinds'])} | {n} | {s['struck']} | {ok}/{n} {what} ({s['recovery_rate']:.0%}) |"
              f" {s['retries_mean']:.2f} | {s['extra_sim_s_median'] if extra else '-'} | {s['clean_success']}/{n} |")
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps({"seeds": args.seeds, "scenarios": summary, "runs": results}, indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
