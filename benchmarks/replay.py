#!/usr/bin/env python3
"""Replay check: each scenario's states.npz replayed through cutpour.running.replay (PyBullet, the PR2
of the URDF, the kitchen and the objects, its own rules for allowed contacts; nothing of the
planner). Per scenario: how many frames have a robot link or a held object more than 5 mm
inside something it may not touch, and the deepest. The test suite asserts none do; this
prints the table for docs/sweeps.md and docs/kinematics.md.

    python benchmarks/replay.py [NAME ...] [--json FILE]      # runs each scenario, then replays it
    python benchmarks/replay.py --states runs/x/states.npz --scenario x
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("names", nargs="*", help="built-in scenarios (default: all, faults included)")
    parser.add_argument("--states", type=Path, help="replay this states.npz (with --scenario)")
    parser.add_argument("--scenario", help="the scenario the states come from")
    parser.add_argument("--json", type=Path)
    args = parser.parse_args(argv)
    sys.path.insert(0, str(ROOT))
    from cutpour.running.replay import PENETRATION_M, replay
    from cutpour.files.scenario import load_scenario

    rows = {}
    if args.states:
        rows[args.scenario] = replay(args.states, load_scenario(args.scenario).kitchen).as_row()
    else:
        from cutpour.running.scenario_run import RunOptions, run_scenario

        names = args.names or sorted([p.stem for p in (ROOT / "scenarios").glob("*.yaml")]
                                     + [f"faults/{p.stem}" for p in (ROOT / "scenarios" / "faults").glob("*.yaml")])
        with tempfile.TemporaryDirectory() as folder:
            for name in names:
                out = Path(folder) / name
                _, _, loaded = run_scenario(name, RunOptions(out=out))
                rows[name] = replay(out / "states.npz", loaded.kitchen).as_row()
                print(name, rows[name], file=sys.stderr)
    print(f"| scenario | frames with a link or held object > {PENETRATION_M * 1000:.0f} mm inside something | deepest |")
    print("|---|---|---|")
    for name, row in rows.items():
        where = f"{row['deepest_mm']} mm ({row['link']} in the {row['into']}, at {row['at_s']} s)" \
            if row["deepest_mm"] > 0 else "none"
        print(f"| {name} | {row['frames']} of {row['of']} | {where} |")
    if args.json:
        args.json.write_text(json.dumps(rows, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
