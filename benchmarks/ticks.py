#!/usr/bin/env python3
"""Tick benchmark: how long a run's longest tick takes in wall time, at which node, against
the run's mean tick (the tree, the hooks and the physics, from one tick's start to the next),
per shipped scenario; with each run's thinking (steps, and wall time per step). A robot that
keeps watching while it thinks has no tick much longer than the others. Measured, never
asserted.

A run is a function of its files and its seed, so its tick k does the same work in every
repeat of it: each tick's time is its least over ``--repeat`` runs (as timeit takes the least
of its repeats), which leaves out what the machine's other processes took from one of them.
The repeats must tick alike, or the benchmark says so and stops.

    python benchmarks/ticks.py [--faults] [--repeat 3] [--json benchmarks/results/ticks.json] [NAME ...]
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time
from pathlib import Path

import py_trees

ROOT = Path(__file__).resolve().parents[1]


class TickClock:
    """The wall time from each tick's start to the next one's, and the tree's tip after it."""

    def __init__(self) -> None:
        self.starts: list[float] = []
        self.tips: list[str] = []

    def install(self) -> None:
        clock, tick = self, py_trees.trees.BehaviourTree.tick

        def timed(tree, *args, **kwargs):  # noqa: ANN001, ANN202
            clock.starts.append(time.perf_counter())
            result = tick(tree, *args, **kwargs)
            tip = tree.tip()
            clock.tips.append(tip.name if tip is not None else "")
            return result

        py_trees.trees.BehaviourTree.tick = timed

    def spans(self, ended: float) -> list[float]:
        """Each tick's wall time (s), from its start to the next one's (the last: to ``ended``)."""
        return [b - a for a, b in zip(self.starts, [*self.starts[1:], ended])]


def least_spans(repeats: list[tuple[list[float], list[str]]]) -> list[float]:
    """Each tick's least wall time over runs that ticked alike (ValueError: they did not)."""
    first_tips = repeats[0][1]
    for spans, tips in repeats[1:]:
        if tips != first_tips:
            raise ValueError(f"the repeats ticked differently ({len(tips)} ticks against {len(first_tips)}): "
                             "a run is no longer a function of its files and seed")
    return [min(times) for times in zip(*(spans for spans, _ in repeats))]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("names", nargs="*", help="scenario names (default: every scenario in scenarios/)")
    parser.add_argument("--faults", action="store_true", help="the fault scenarios too")
    parser.add_argument("--repeat", type=int, default=3, help="runs of each scenario; a tick's time is its least")
    parser.add_argument("--json", type=Path)
    args = parser.parse_args()
    from cutpour.running.scenario_run import RunOptions, run_scenario

    names = args.names or sorted(p.stem for p in (ROOT / "scenarios").glob("*.yaml"))
    if args.faults and not args.names:
        names += sorted(p.stem for p in (ROOT / "scenarios" / "faults").glob("*.yaml"))
    clock = TickClock()
    clock.install()
    rows = {}
    for name in names:
        repeats = []
        for _ in range(max(args.repeat, 1)):
            clock.starts, clock.tips = [], []
            with tempfile.TemporaryDirectory() as out:
                report, _, _ = run_scenario(name, RunOptions(out=Path(out)))
                ended = time.perf_counter()
            repeats.append((clock.spans(ended), clock.tips))
        spans = least_spans(repeats)
        k = max(range(len(spans)), key=spans.__getitem__)
        longest, node, mean = spans[k], clock.tips[k], sum(spans) / len(spans)
        thinking = getattr(report, "thinking", None) or {"steps": 0, "wall_s": 0.0}
        rows[name] = {"status": report.status, "expect_passed": report.expect["passed"], "ticks": report.ticks,
                      "sim_time_s": report.sim_time_s, "wall_s": round(report.wall_time_s, 2),
                      "longest_tick_ms": round(longest * 1000, 1), "longest_at": node,
                      "mean_tick_ms": round(mean * 1000, 2), "ratio": round(longest / mean, 1),
                      "thinking_steps": thinking["steps"],
                      "ms_per_step": round(1000 * thinking["wall_s"] / max(thinking["steps"], 1), 3)}
        r = rows[name]
        print(f"{name}: {r['status']}, longest tick {r['longest_tick_ms']} ms ({r['ratio']}x the mean "
              f"{r['mean_tick_ms']} ms) at {node}; {r['thinking_steps']} steps, {r['ms_per_step']} ms a step",
              flush=True)
    print("\n| scenario | status | ticks | mean tick ms | longest tick ms | ratio | at | steps | ms/step |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name, r in rows.items():
        print(f"| {name} | {r['status']} | {r['ticks']} | {r['mean_tick_ms']} | {r['longest_tick_ms']} | "
              f"{r['ratio']}x | {r['longest_at'].rsplit('/', 1)[-1]} | {r['thinking_steps']} | {r['ms_per_step']} |")
    worst = max(rows.values(), key=lambda r: r["ratio"])
    print(f"\nworst ratio {worst['ratio']}x ({worst['longest_at']})")
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(rows, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
