#!/usr/bin/env python3
"""What a run's page and its video cost. For each scenario, in new processes: the run with
--no-view, the same run writing view.html (the page's share of the run's wall time), and the
run recording its video with each renderer (the video's cost per simulated second, at
1280x720 and 15 frames per simulated second). Measured, never asserted.

    python benchmarks/pages.py [--repeat 3] [--renderers egl tiny] [--json benchmarks/results/pages.json] [NAME ...]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def timed_run(name: str, *options: str, renderer: str | None = None) -> tuple[float, dict]:
    """A cold run's wall time (s) and its report."""
    env = dict(os.environ, **({"CUTPOUR_RENDERER": renderer} if renderer else {}))
    with tempfile.TemporaryDirectory() as out:
        started = time.perf_counter()
        subprocess.run([sys.executable, "-m", "cutpour.faces.cli", "run", name, "--out", out, *options],
                       capture_output=True, text=True, cwd=ROOT, env=env, check=False)
        wall = time.perf_counter() - started
        return wall, json.loads((Path(out) / "report.json").read_text())


def page_seconds(name: str) -> float:
    """How long writing view.html takes alone, from a kept run's folder."""
    with tempfile.TemporaryDirectory() as out:
        subprocess.run([sys.executable, "-m", "cutpour.faces.cli", "run", name, "--out", out, "--no-view"],
                       capture_output=True, cwd=ROOT, check=False)
        code = ("import sys, time; from cutpour.faces.view import write_run_page; t = time.perf_counter(); "
                "write_run_page(sys.argv[1]); print(time.perf_counter() - t)")
        run = subprocess.run([sys.executable, "-c", code, out], capture_output=True, text=True, cwd=ROOT, check=True)
        return float(run.stdout.strip().splitlines()[-1])


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("names", nargs="*", default=["bread_island", "pour_island", "cut_slip"])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--renderers", nargs="*", default=["egl", "tiny"])
    parser.add_argument("--json", type=Path)
    args = parser.parse_args()
    rows = {}
    for name in args.names:
        plain = [timed_run(name, "--no-view") for _ in range(args.repeat)]
        viewed = [timed_run(name) for _ in range(args.repeat)]
        sim = plain[0][1]["sim_time_s"]
        row = {"sim_time_s": sim, "wall_s_no_view": round(statistics.median(w for w, _ in plain), 2),
               "wall_s_with_view": round(statistics.median(w for w, _ in viewed), 2),
               "page_s": round(statistics.median(page_seconds(name) for _ in range(args.repeat)), 3)}
        row["page_share"] = round(row["page_s"] / row["wall_s_no_view"], 3)
        for renderer in args.renderers:
            recorded = [timed_run(name, "--record", "--no-view", renderer=renderer) for _ in range(max(1, args.repeat - 1))]
            wall = statistics.median(w for w, _ in recorded)
            row[f"wall_s_{renderer}"] = round(wall, 2)
            row[f"video_s_per_sim_s_{renderer}"] = round((wall - row["wall_s_no_view"]) / sim, 3)
        rows[name] = row
        print(name, json.dumps(row), flush=True)
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(rows, indent=2) + "\n")
    print(markdown(rows, args.renderers))
    return 0


def markdown(rows: dict, renderers: list[str]) -> str:
    """The table docs/pages.md shows."""
    lines = ["| scenario | sim s | run s | view.html s (share) | "
             + " | ".join(f"video, {r}: run s (s per sim s)" for r in renderers) + " |",
             "|---|---|---|---|" + "---|" * len(renderers)]
    for name, r in rows.items():
        videos = [f"{r[f'wall_s_{k}']:.1f} ({r[f'video_s_per_sim_s_{k}']:.2f})" for k in renderers]
        lines.append(f"| {name} | {r['sim_time_s']:.1f} | {r['wall_s_no_view']:.2f} | "
                     f"{r['page_s']:.2f} ({100 * r['page_share']:.1f}%) | " + " | ".join(videos) + " |")
    return "\n".join(lines)

if __name__ == "__main__":
    raise SystemExit(main())
