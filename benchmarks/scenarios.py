#!/usr/bin/env python3
"""Scenario benchmark: wall time from a cold start (a new process, imports and world building
included), simulated time and real-time factor, per scenario. Measured, never asserted.

    python benchmarks/scenarios.py [--repeat 3] [--json benchmarks/results/scenarios.json] [NAME ...]
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("names", nargs="*", help="scenario names (default: every scenario in scenarios/)")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--json", type=Path)
    args = parser.parse_args()
    names = args.names or sorted(p.stem for p in (ROOT / "scenarios").glob("*.yaml"))
    rows = {}
    for name in names:
        walls, report = [], {}
        for _ in range(args.repeat):
            with tempfile.TemporaryDirectory() as out:
                started = time.perf_counter()
                run = subprocess.run([sys.executable, "-m", "cutpour.faces.cli", name, "--out", out],
                                     capture_output=True, text=True, cwd=ROOT)
                walls.append(time.perf_counter() - started)
                report = json.loads((Path(out) / "report.json").read_text())
        wall = statistics.median(walls)
        rows[name] = {
            "exit_code": run.returncode, "status": report["status"], "expect_passed": report["expect"]["passed"],
            "wall_s_cold": round(wall, 2), "wall_s_min": round(min(walls), 2), "run_wall_s": report["wall_time_s"],
            "sim_time_s": report["sim_time_s"], "real_time_factor": round(report["sim_time_s"] / wall, 1),
            "slices": len(report["outcome"]["slices"]),
        }
    print("| scenario | status | expect | wall s (cold, median) | sim s | real-time factor | slices |")
    print("|---|---|---|---|---|---|---|")
    for name, r in rows.items():
        print(f"| {name} | {r['status']} | {'met' if r['expect_passed'] else 'NOT met'} | {r['wall_s_cold']:.2f} | "
              f"{r['sim_time_s']:.1f} | {r['real_time_factor']:.1f}x | {r['slices']} |")
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(rows, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
