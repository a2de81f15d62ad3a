#!/usr/bin/env python3
"""Write down what a leaf's planner reads when it starts in a run (cutpour.planning.record), for
a test to plan from again with no simulator. A developer's tool, run by hand:

    python tests/states/capture.py tests/states/CASE.yaml NODE_PATH_ENDING [--nth N] --out tests/states/NAME.json

runs the scenario and records the N-th (1: the first) start of the leaf whose path ends with
NODE_PATH_ENDING (``sequence/approach``, say), with the scenario's file name (kept beside the
record: its kitchen and objects' knowledge are read from it again) and the leaf's type.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
from pathlib import Path

from cutpour.planning.record import record_state
from cutpour.running import scenario_run
from cutpour.running.scenario_run import RunOptions, run_scenario


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("scenario")
    parser.add_argument("node")
    parser.add_argument("--nth", type=int, default=1)
    parser.add_argument("--out", type=Path, required=True)
    args = parser.parse_args()
    seen = []
    original = scenario_run.RunContext

    def capture(leaf) -> None:  # noqa: ANN001
        if not leaf.name.endswith(args.node) or not hasattr(leaf, "PARAMS"):
            return
        seen.append(leaf.name)
        if len(seen) == args.nth:
            params = {p.name: leaf.value(p.name) for p in leaf.PARAMS}
            record = {"scenario": Path(args.scenario).name, "node": leaf.name, "type": leaf.NODE_TYPE,
                      **record_state(leaf.state, params)}
            args.out.write_text(json.dumps(record, indent=1) + "\n")

    def context(*a, **kw):  # noqa: ANN002, ANN003, ANN202
        made = original(*a, **kw)
        made.on_start.append(capture)
        return made

    scenario_run.RunContext = context
    with tempfile.TemporaryDirectory() as out:
        run_scenario(args.scenario, RunOptions(out=Path(out), view=False))
    if len(seen) < args.nth:
        print(f"{args.node}: started {len(seen)} times, not {args.nth}", file=sys.stderr)
        return 1
    print(f"{args.out}: {seen[args.nth - 1]}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
