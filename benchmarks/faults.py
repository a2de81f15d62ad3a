#!/usr/bin/env python3
"""Fault benchmark: the sweep of every fault scenario (sweeps/faults_*.yaml: each object moved
by up to 2 cm and 5 degrees, another seed, the fault at another moment), and per fault kind
how often the task recovered (met its expect block: a success, or for `missing` the failure
told truthfully) and the retries it took. Measured, never asserted.

    python benchmarks/faults.py [--workers 2] [--ray [ADDRESS]] [--json benchmarks/results/faults.json] [NAME ...]
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("names", nargs="*", help="fault scenarios (default: all)")
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--ray", nargs="?", const=True, default=None)
    parser.add_argument("--json", type=Path)
    args = parser.parse_args(argv)
    sys.path.insert(0, str(ROOT))
    from cutpour.running.sweeping import run_sweep
    from cutpour.files.yamlsource import load_yaml

    files = sorted((ROOT / "sweeps").glob("faults_*.yaml"))
    if args.names:
        files = [f for f in files if f.stem.removeprefix("faults_") in args.names]
    rows = []
    with tempfile.TemporaryDirectory() as folder:
        for file in files:
            name = file.stem.removeprefix("faults_")
            kind = load_yaml(ROOT / "scenarios" / "faults" / f"{name}.yaml")["faults"][0]["kind"]
            summary = run_sweep(str(file), workers=args.workers, ray=args.ray, out=Path(folder) / name)
            records = [json.loads(line) for line in (Path(folder) / name / "cases.jsonl").read_text().splitlines()]
            rows.append({"scenario": name, "fault": kind, "cases": summary.data["cases"], "met": summary.data["met"],
                         "rate": summary.success_rate, "interval": summary.data["success_interval_95"],
                         "retries_mean": round(statistics.mean(r.get("retries") or 0 for r in records), 2),
                         "failures": summary.data["failures"]})
            print(f"{name}: {summary.data['met']}/{summary.data['cases']}", file=sys.stderr)
    print("| fault kind | scenario | cases | expect met | 95% interval | retries (mean) |")
    print("|---|---|---|---|---|---|")
    for row in rows:
        low, high = row["interval"]
        print(f"| {row['fault']} | {row['scenario']} | {row['cases']} | {row['met']} ({row['rate']:.0%}) | "
              f"{low:.0%} to {high:.0%} | {row['retries_mean']} |")
    if args.json:
        args.json.write_text(json.dumps(rows, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
