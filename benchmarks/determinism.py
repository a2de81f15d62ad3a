#!/usr/bin/env python3
"""Is a run the same on every machine? Runs every shipped and fault scenario, and a sweep's
first cases, once per numeric setting (a BLAS kernel, numpy's SIMD paths, the thread count,
the hash seed), each in a fresh process, and compares what they wrote: trace.jsonl byte for
byte, report.json once its ``wall_*`` keys are dropped, a sweep's cases.jsonl likewise.
Measured and printed, never asserted (tests/test_determinism.py asserts a few runs).

    python benchmarks/determinism.py [--settings default,haswell] [--sweep cut_island] [--cases 20]
                                     [--workers 2] [--json benchmarks/results/determinism.json] [NAME ...]

Before and after a change of structure (a refactoring must not change a run): ``--save
FILE`` keeps what the first setting's runs wrote, and ``--against FILE``, run at the other
commit, compares its runs with them (one setting is then enough).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from cutpour.running.report import without_wall_times

ROOT = Path(__file__).resolve().parents[1]

#: The settings a run must not notice. ``default`` leaves numpy to pick (SkylakeX kernels and
#: AVX-512 paths on a processor that has them); the others are what another machine would pick.
SETTINGS: dict[str, dict[str, str]] = {
    "default": {},
    "haswell": {"OPENBLAS_CORETYPE": "Haswell"},
    "skylakex": {"OPENBLAS_CORETYPE": "SkylakeX"},
    "sandybridge": {"OPENBLAS_CORETYPE": "Sandybridge"},
    "no-avx512": {"NPY_DISABLE_CPU_FEATURES": "X86_V4 AVX512_ICL"},
    "threads-1": {"OPENBLAS_NUM_THREADS": "1", "OMP_NUM_THREADS": "1"},
    "hashseed-1": {"PYTHONHASHSEED": "1"},
}
CLEARED = ("OPENBLAS_CORETYPE", "NPY_DISABLE_CPU_FEATURES", "OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "PYTHONHASHSEED")


def environment(setting: str) -> dict[str, str]:
    clean = {k: v for k, v in os.environ.items() if k not in CLEARED}
    return {**clean, **SETTINGS[setting]}


def run_files(name: str, setting: str, out: Path) -> dict[str, object]:
    """What one run of ``name`` under ``setting`` leaves that must not depend on it."""
    subprocess.run([sys.executable, "-m", "cutpour.faces.cli", "run", name, "--out", str(out), "--no-view"],
                   env=environment(setting), capture_output=True, text=True, cwd=ROOT, timeout=1800)
    report = out / "report.json"
    trace = out / "trace.jsonl"
    return {"trace": trace.read_bytes() if trace.exists() else b"",
            "report": without_wall_times(json.loads(report.read_text())) if report.exists() else None}


def sweep_files(name: str, cases: int, setting: str, out: Path) -> dict[str, object]:
    subprocess.run([sys.executable, "-m", "cutpour.faces.cli", "sweep", name, "--cases", str(cases), "--out", str(out),
                    "--no-view", "--workers", "1"], env=environment(setting), capture_output=True, text=True,
                   cwd=ROOT, timeout=7200)
    lines = (out / "cases.jsonl").read_text().splitlines() if (out / "cases.jsonl").exists() else []
    records = sorted((without_wall_times(json.loads(line)) for line in lines), key=lambda r: str(r.get("id")))
    return {"cases": records}


def _storable(files: dict[str, object]) -> dict[str, object]:
    """What a run or a sweep wrote, as JSON data (a trace as text)."""
    return {k: v.decode() if isinstance(v, bytes) else v for k, v in files.items()}


def scenario_names() -> list[str]:
    shipped = sorted(p.stem for p in (ROOT / "scenarios").glob("*.yaml"))
    faults = sorted(str(p.relative_to(ROOT)) for p in (ROOT / "scenarios" / "faults").glob("*.yaml"))
    return shipped + faults


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("names", nargs="*", help="scenarios (default: every shipped and fault scenario)")
    parser.add_argument("--settings", default="default,haswell",
                        help=f"comma-separated, the first is the reference ({', '.join(SETTINGS)})")
    parser.add_argument("--sweep", default="cut_island", help="a sweep whose first cases are compared too ('' for none)")
    parser.add_argument("--cases", type=int, default=20)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--json", type=Path)
    parser.add_argument("--save", type=Path, help="keep what the first setting's runs wrote in this file")
    parser.add_argument("--against", type=Path, help="compare the first setting's runs with those --save kept")
    args = parser.parse_args()
    settings = args.settings.split(",")
    unknown = [s for s in settings if s not in SETTINGS]
    if unknown or len(settings) < (1 if args.against or args.save else 2):
        parser.error(f"--settings: two or more of {', '.join(SETTINGS)} (one with --save or --against)")
    names = args.names or scenario_names()
    with tempfile.TemporaryDirectory(prefix="cutpour-determinism-") as tmp:
        jobs = {(name, s): (run_files, (name, s, Path(tmp) / f"{i}-{s}")) for i, name in enumerate(names) for s in settings}
        if args.sweep:
            jobs.update({(f"sweep {args.sweep} ({args.cases} cases)", s):
                         (sweep_files, (args.sweep, args.cases, s, Path(tmp) / f"sweep-{s}")) for s in settings})
        with ThreadPoolExecutor(args.workers) as pool:
            futures = {key: pool.submit(fn, *fn_args) for key, (fn, fn_args) in jobs.items()}
            results = {key: f.result() for key, f in futures.items()}
    if args.save:
        args.save.write_text(json.dumps({what: _storable(results[(what, settings[0])])
                                         for what in dict.fromkeys(key[0] for key in jobs)}))
    kept = json.loads(args.against.read_text()) if args.against else {}
    rows, identical = {}, 0
    for what in dict.fromkeys(key[0] for key in jobs):
        reference = results[(what, settings[0])]
        differing = [s for s in settings[1:] if results[(what, s)] != reference]
        if args.against and kept.get(what) != _storable(reference):
            differing.insert(0, f"{settings[0]} against {args.against.name}")
        missing = reference.get("report", True) is None or reference.get("cases", True) == []
        rows[what] = {"identical": not differing and not missing, "differs_under": differing, "missing": missing}
        identical += rows[what]["identical"]
        state = "identical" if rows[what]["identical"] else ("no output" if missing else "differs under " + ", ".join(differing))
        print(f"{what:48s} {state}")
    print(f"{identical} of {len(rows)} identical under {', '.join(settings)}")
    if args.json:
        args.json.write_text(json.dumps({"settings": settings, "identical": identical, "of": len(rows), "rows": rows},
                                        indent=1) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
