#!/usr/bin/env python3
"""Replay check: a run's states.npz replayed through a check that knows nothing of the planner:
the PR2 body of the URDF in PyBullet at the recorded base pose and joints, the kitchen's
counters, walls and sink basin as the world builds them, and PyBullet's closest points between
every robot link and every piece of furniture. Per scenario: how many frames have a link more
than 5 mm inside the furniture, and the deepest. Measured, never asserted (the arm is not
collision-checked yet: this is what the collision issue is judged by).

    python benchmarks/replay.py [NAME ...] [--json FILE]      # runs each scenario, then replays it
    python benchmarks/replay.py --states runs/x/states.npz --scenario x
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
PENETRATION_M = 0.005


def replay(states: Path, scenario: str) -> dict:
    """Frames with a robot link more than PENETRATION_M inside the furniture, and the deepest."""
    import pybullet

    from cutpour.scenario import load_scenario
    from cutpour.world.kitchen import build_kitchen
    from cutpour.world.pr2 import load_pr2

    data = np.load(states)
    kitchen = load_scenario(scenario).kitchen
    client = pybullet.connect(pybullet.DIRECT)
    try:
        furniture = {body: name for name, bodies in build_kitchen(client, kitchen).items() for body in bodies}
        x, y, yaw = data["base"][0]
        robot = load_pr2(client, (x, y, 0.0), yaw)
        names = [n for n in data["joint_names"] if n in robot.joint_index]
        columns = [list(data["joint_names"]).index(n) for n in names]
        links = {index: name for name, index in robot.link_index.items()}
        frames, deepest = 0, (0.0, "", "", 0.0)
        for q, t in zip(data["q"], data["t"]):
            robot.set_joint_positions(names, q[columns])
            worst = 0.0
            for body, surface in furniture.items():
                for contact in pybullet.getClosestPoints(robot.body, body, 0.0, physicsClientId=client):
                    depth = -contact[8]
                    worst = max(worst, depth)
                    if depth > deepest[0]:
                        deepest = (depth, links.get(contact[3], "base"), surface, float(t))
            frames += worst > PENETRATION_M
        return {"frames": int(frames), "of": int(len(data["t"])), "deepest_mm": round(deepest[0] * 1000, 1),
                "link": deepest[1], "into": deepest[2], "at_s": round(deepest[3], 2)}
    finally:
        pybullet.disconnect(client)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("names", nargs="*", help="built-in scenarios (default: all of scenarios/)")
    parser.add_argument("--states", type=Path, help="replay this states.npz (with --scenario)")
    parser.add_argument("--scenario", help="the scenario the states come from")
    parser.add_argument("--json", type=Path)
    args = parser.parse_args(argv)
    sys.path.insert(0, str(ROOT))
    rows = {}
    if args.states:
        rows[args.scenario] = replay(args.states, args.scenario)
    else:
        from cutpour.scenario_run import RunOptions, run_scenario

        names = args.names or sorted(p.stem for p in (ROOT / "scenarios").glob("*.yaml"))
        with tempfile.TemporaryDirectory() as folder:
            for name in names:
                run_scenario(name, RunOptions(out=Path(folder) / name))
                rows[name] = replay(Path(folder) / name / "states.npz", name)
                print(name, rows[name], file=sys.stderr)
    print(f"| scenario | frames with a link > {PENETRATION_M * 1000:.0f} mm inside the furniture | deepest |")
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
