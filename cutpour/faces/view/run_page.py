"""A run's page: its tree coloured by how each node last ended, a timeline of its leaves, plots
of what states.npz recorded, the expect checks, the faults, and the video when there is one.

Everything is read from the run's folder (report.json, trace.jsonl, tree.json, states.npz),
so ``bt-run view RUN_DIR`` draws any kept run again, long after it ran.
"""

from __future__ import annotations

import math
import os
import zipfile
import zlib
from pathlib import Path
from typing import Any

import numpy as np

from cutpour.errors import InputError
from cutpour.faces.view.page import read_json, read_json_lines, write_page

__all__ = ["run_data", "write_run_page", "leaf_spans", "VIDEO_NAMES"]

#: How long one tick lasts (s): a leaf that ends at a tick ran until the next one.
TICK_S = 1.0 / 30.0
#: At most this many points per plotted series: a browser draws them at once.
MAX_POINTS = 2000
#: What ``bt-run view`` looks for as the run's video, beside its files.
VIDEO_NAMES = ("video.webm", "video.mp4", "video.gif")
TERMINAL = ("SUCCESS", "FAILURE")


def _finite(values: np.ndarray, digits: int) -> list:
    return [round(float(v), digits) if math.isfinite(v) else None for v in values]


def _walk(node: dict) -> Any:
    yield node
    for child in node["children"]:
        yield from _walk(child)


def _leaves(tree: dict | None, trace: list[dict]) -> list[str]:
    """The leaves in tree order (from the trace when the run has no tree.json: every node no
    other node's name is under)."""
    if tree is not None:
        return [n["node"] for n in _walk(tree["root"]) if not n["children"]]
    names = list(dict.fromkeys(e["node"] for e in trace))
    return [n for n in names if not any(other.startswith(n + "/") for other in names)]


def leaf_spans(trace: list[dict], leaf: str, end_s: float, condition: bool = False) -> list[dict]:
    """When ``leaf`` ran and how each run of it ended: SUCCESS, FAILURE, STOPPED (halted by
    its parent) or RUNNING (still, when the run ended); a condition's failure is its answer
    NO (it chose a branch), not a failure. Back-to-back ticks that ended alike (a condition
    asked on every tick) are one span."""
    spans: list[dict] = []
    started: float | None = None

    def add(start: float, end: float, status: str, message: str) -> None:
        last = spans[-1] if spans else None
        if last and last["status"] == status and last["message"] == message and start <= last["end"] + TICK_S / 10:
            last["end"] = round(end, 4)
        else:
            spans.append({"start": round(start, 4), "end": round(end, 4), "status": status, "message": message})

    for event in trace:
        if event["node"] != leaf:
            continue
        now, status, message = event["sim_time_s"], event["status"], event.get("message", "")
        if status == "RUNNING":
            started = now if started is None else started
        elif status in TERMINAL:
            add(now if started is None else started, now + TICK_S,
                "NO" if condition and status == "FAILURE" else status, message)
            started = None
        elif status == "INVALID" and started is not None:
            add(started, now, "STOPPED", message)
            started = None
    if started is not None:
        add(started, end_s, "RUNNING", "")
    return spans


def thought_spans(events: list[dict]) -> list[dict]:
    """When a leaf thought (its events' ``thought``: [began s, ended s, steps]), each span
    once, lasting at least the tick it thought in."""
    spans: dict[tuple, dict] = {}
    for event in events:
        for began, ended, steps in event.get("thought", ()):
            spans[(began, ended, steps)] = {"start": round(began, 4), "end": round(max(ended, began) + TICK_S, 4),
                                            "steps": steps}
    return list(spans.values())


def _last_status(trace: list[dict]) -> dict[str, dict]:
    """Each node's last status that meant something (INVALID after an end keeps the end), with
    its message, and how often it failed and succeeded."""
    nodes: dict[str, dict] = {}
    for event in trace:
        node = nodes.setdefault(event["node"], {"status": "INVALID", "message": "", "failures": 0, "successes": 0})
        if event["status"] != "INVALID":
            node["status"], node["message"] = event["status"], event.get("message", "")
            node["at"] = event["sim_time_s"]
        node["failures"] += event["status"] == "FAILURE"
        node["successes"] += event["status"] == "SUCCESS"
    return nodes


def _series(states: Any) -> dict:
    """What the plots draw, thinned to MAX_POINTS: beads in each container and elsewhere, the
    grippers' heights, the least clearance (mm)."""
    t = states["t"]
    stride = max(1, math.ceil(len(t) / MAX_POINTS))
    pick = slice(None, None, stride)
    beads = {name[:-len(".beads")]: states[name] for name in states.files if name.endswith(".beads")}
    series: dict[str, Any] = {"t": _finite(t[pick], 3), "beads": {n: b[pick].tolist() for n, b in beads.items()}}
    if beads:
        total = sum(beads.values())
        series["elsewhere"] = (int(total[0]) - total)[pick].tolist()  # in the air, or spilled
    if "grippers" in states.files:
        heights = states["grippers"][:, :, 2]
        series["grippers"] = {arm: _finite(heights[pick, i], 4) for i, arm in enumerate(("right", "left"))}
    series["clearance_mm"] = _finite(states["clearance"][pick] * 1000.0, 1)
    return series


def _unique_labels(rows: list[dict]) -> list[str]:
    """Each row's label, followed, when other rows have the same name, by the parts of its
    path where it parts from theirs (``detect · pour#2/retry``): the timeline's rows are named
    by them."""
    labels = []
    for row in rows:
        path = row["node"].split("/")
        where: set[int] = set()
        for twin in (r for r in rows if r is not row and r["label"] == row["label"]):
            other = twin["node"].split("/")
            where.add(next((i for i, (a, b) in enumerate(zip(path, other)) if a != b), min(len(path), len(other)) - 1))
        labels.append(row["label"] + (" \u00b7 " + "/".join(path[i] for i in sorted(where)) if where else ""))
    return labels


def _video(folder: Path, video: Path | None) -> str | None:
    if video is None:
        video = next((folder / n for n in VIDEO_NAMES if (folder / n).is_file()), None)
    if video is None or not Path(video).is_file():
        return None
    return Path(os.path.relpath(Path(video).resolve(), folder.resolve())).as_posix()


def run_data(folder: Path, video: Path | None = None) -> dict:
    """Everything the run page draws, read from the run's folder; an InputError saying what is
    wrong when its files are damaged (cut short, of something else, of the wrong types)."""
    try:
        return _run_data(Path(folder), video)
    except (KeyError, TypeError, ValueError, AttributeError, IndexError) as error:
        raise InputError(f"{folder}: not a run's files as cutpour writes them ({type(error).__name__}: "
                         f"{error}); run the scenario again to write them") from None


def _run_data(folder: Path, video: Path | None) -> dict:
    report = read_json(folder / "report.json", "a run's report", ("scenario", "status", "sim_time_s"))
    trace_file = folder / "trace.jsonl"
    trace = read_json_lines(trace_file, "a run's trace", ("seq", "tick", "sim_time_s", "node", "status")) \
        if trace_file.is_file() else []
    tree_file = folder / "tree.json"
    tree = read_json(tree_file, "a run's tree", ("root",)) if tree_file.is_file() else None
    end = float(report.get("sim_time_s", 0.0))
    shape = tree and {n["node"]: n for n in _walk(tree["root"])}
    events: dict[str, list[dict]] = {}  # each node's events, so each leaf's spans read only its own
    for event in trace:
        events.setdefault(event["node"], []).append(event)
    rows = [{"node": leaf, "label": (shape[leaf]["label"] if shape else leaf.rsplit("/", 1)[-1]),
             "spans": leaf_spans(events.get(leaf, []), leaf, end, bool(shape and shape[leaf].get("condition"))),
             "thinking": thought_spans(events.get(leaf, []))}
            for leaf in _leaves(tree, trace)]
    series = None
    if (folder / "states.npz").is_file():
        try:
            with np.load(folder / "states.npz") as states:
                series = _series(states)
        except (OSError, ValueError, KeyError, EOFError, zipfile.BadZipFile, zlib.error) as error:
            raise InputError(f"{folder / 'states.npz'}: not a run's states: {error}") from None
    rows = [r for r in rows if r["spans"]]
    for row, label in zip(rows, _unique_labels(rows)):
        row["label"] = label
    return {
        "report": report, "tree": tree, "nodes": _last_status(trace), "rows": rows,
        "series": series, "video": _video(folder, video), "folder": folder.resolve().name,
    }


def write_run_page(folder: Path, video: Path | None = None) -> Path:
    """``folder/view.html`` for the run kept in ``folder``."""
    data = run_data(folder, video)
    report = data["report"]
    return write_page(Path(folder) / "view.html", f"{report['scenario']}: {report['status']}", "run.js", data)
