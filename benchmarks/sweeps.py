#!/usr/bin/env python3
"""Sweep throughput: cases per minute on the local process pool and on a local Ray cluster,
with 1 and 2 workers, on a sweep whose every case really runs (weisswurst_island moved about a
little: about 12 s of simulated cutting each), and Ray's overhead per case. Measured, never
asserted.

    python benchmarks/sweeps.py [--cases 12] [--json benchmarks/results/sweeps.json]
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]

SWEEP = """name: throughput
doc: weisswurst_island moved about a little (every case cuts).
scenario: weisswurst_island
cases: {cases}
seed: 3
vary:
  objects.weisswurst.at: {{uniform: [[-0.94, 0.86], [-0.90, 0.90]]}}
  objects.weisswurst.yaw_deg: {{uniform: [-10, 10]}}
  seed: {{integers: [0, 1000]}}
"""


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--cases", type=int, default=12)
    parser.add_argument("--json", type=Path)
    args = parser.parse_args(argv)
    sys.path.insert(0, str(ROOT))
    from cutpour.running.sweeping import run_sweep

    rows = {}
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "throughput.yaml"
        path.write_text(SWEEP.format(cases=args.cases))
        for backend in ("pool", "ray"):
            for workers in (1, 2):
                started = time.perf_counter()
                summary = run_sweep(str(path), workers=workers, ray=True if backend == "ray" else None,
                                    out=Path(folder) / f"{backend}{workers}")
                wall = time.perf_counter() - started
                rows[f"{backend} x{workers}"] = {"backend": backend, "workers": workers, "cases": args.cases,
                                                 "wall_s": round(wall, 2),
                                                 "cases_per_min": round(60 * args.cases / wall, 1),
                                                 "success_rate": summary.success_rate}
        import ray

        started = time.perf_counter()
        ray.init(num_cpus=1, include_dashboard=False, log_to_driver=False)
        start_s = time.perf_counter() - started

        @ray.remote
        def nothing(spec: dict) -> dict:
            return spec

        ray.get(nothing.remote({}))  # a worker up
        started = time.perf_counter()
        for _ in range(50):
            ray.get(nothing.remote({"id": 0, "values": {}}))
        per_task_ms = (time.perf_counter() - started) / 50 * 1000
        ray.shutdown()
    one = rows["pool x1"]["wall_s"], rows["ray x1"]["wall_s"]
    overhead = {"cluster_start_s": round(start_s, 2), "task_round_trip_ms": round(per_task_ms, 2),
                "per_case_s_vs_pool_1_worker": round((one[1] - one[0]) / args.cases, 3)}
    print("| backend | workers | cases | wall s | cases per minute |")
    print("|---|---|---|---|---|")
    for row in rows.values():
        print(f"| {row['backend']} | {row['workers']} | {row['cases']} | {row['wall_s']} | {row['cases_per_min']} |")
    print(f"Ray: a local cluster starts in {overhead['cluster_start_s']} s; a task's round trip takes "
          f"{overhead['task_round_trip_ms']} ms; with 1 worker a case costs "
          f"{overhead['per_case_s_vs_pool_1_worker']} s "
          "more on Ray than on the pool (the cluster's start included)")
    if args.json:
        args.json.write_text(json.dumps({"rows": rows, "ray_overhead": overhead}, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
