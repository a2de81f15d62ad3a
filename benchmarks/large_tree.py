#!/usr/bin/env python3
"""Large-tree benchmark: a generated tree of N nodes (nested sequences, fallbacks and retries
of wait and succeed leaves), how long ``bt-run validate`` takes on it, and how often the YAML
is parsed. Measured, never asserted.

    python benchmarks/large_tree.py [--nodes 5000] [--repeat 3] [--keep FILE]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def generate(nodes: int, seed: int = 0, fanout: int = 4) -> str:
    """A tree file of about ``nodes`` nodes: composites of ``fanout`` children, every third
    composite wrapped in a retry, leaves wait or succeed; written in block style."""
    rng = np.random.default_rng(seed)
    lines = ["name: large", "doc: A generated tree (benchmarks/large_tree.py).", "root:"]
    count = 0

    def node(indent: int, budget: int) -> None:
        nonlocal count
        pad = " " * indent
        count += 1
        if budget <= 1:
            if rng.random() < 0.5:
                lines.append(f"{pad}wait: {{seconds: {round(float(rng.uniform(0, 0.1)), 3)}}}")
            else:
                lines.append(f"{pad}succeed: {{}}")
            return
        if count % 3 == 0:
            lines.append(f"{pad}retry:")
            lines.append(f"{pad}  attempts: 2")
            lines.append(f"{pad}  child:")
            node(indent + 4, budget - 1)
            return
        kind = "sequence" if rng.random() < 0.6 else "fallback"
        lines.append(f"{pad}{kind}:")
        lines.append(f"{pad}  children:")
        rest = budget - 1
        shares = [rest // fanout + (1 if i < rest % fanout else 0) for i in range(fanout)]
        for share in (s for s in shares if s > 0):
            lines.append(f"{pad}    -")
            node(indent + 6, share)

    node(2, nodes)
    return "\n".join(lines) + "\n"


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--nodes", type=int, default=5000)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--keep", type=Path, help="also write the generated tree here")
    args = parser.parse_args(argv)
    sys.path.insert(0, str(ROOT))
    import yaml

    from cutpour.files.validate import validate_paths

    text = generate(args.nodes)
    if args.keep:
        args.keep.write_text(text)
    parses = {"n": 0}
    for name in ("compose", "parse"):  # count how often the file's YAML is read
        original = getattr(yaml, name)

        def counted(*a, _original=original, **k):  # noqa: ANN002, ANN003, ANN202
            parses["n"] += 1
            return _original(*a, **k)

        setattr(yaml, name, counted)
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "large.yaml"
        path.write_text(text)
        times = []
        for _ in range(args.repeat):
            parses["n"] = 0
            started = time.perf_counter()
            report = validate_paths([str(path)])
            times.append(time.perf_counter() - started)
        if report.problems:  # over a limit (the file's size, say): said, not measured
            print("\n".join(report.lines[:5]), file=sys.stderr)
            return 1
    print(f"{args.nodes} nodes ({len(text.splitlines())} lines, {len(text) / 1e6:.2f} MB): validate "
          f"{statistics.median(times):.2f} s median of {args.repeat} (min {min(times):.2f} s), "
          f"the YAML parsed {parses['n']} time(s) per validation")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
