"""A sweep's page: the success rate with its interval, the failures grouped by reason, every
case in a sortable table linked to its own page, and a map of the kitchen with each case's
objects drawn where they stood, coloured by whether the case met its expect.

Read from the sweep's folder: summary.json, cases.jsonl, and each case's scenario.yaml (where
its objects and the robot stood) and view.html (kept cases only).
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import yaml

from cutpour.errors import InputError
from cutpour.faces.view.page import read_json, read_json_lines, write_page

__all__ = ["sweep_data", "write_sweep_page"]


def _case_folder(folder: Path, case_id: int) -> Path:
    return folder / "cases" / f"{case_id:05d}"


def _placed(scenario: dict) -> dict:
    """Where a case's robot and objects stood (x, y in the world), from its scenario."""
    objects = {}
    for name, placed in (scenario.get("objects") or {}).items():
        if placed.get("at") is not None:
            objects[name] = [float(v) for v in placed["at"][:2]]
        elif placed.get("pose") is not None:
            objects[name] = [float(v) for v in placed["pose"]["xyz"][:2]]
    base = ((scenario.get("robot") or {}).get("base") or {})
    return {"objects": objects, "base": base.get("xy"), "yaw_deg": base.get("yaw_deg", 0.0)}


def _kitchen(scenario: dict, scenario_file: Path) -> dict | None:
    """The kitchen a case's scenario (read from ``scenario_file``) names, as data (surfaces,
    walls, sink, floor)."""
    from cutpour.files.scenario import _kitchen_path

    reference = scenario.get("kitchen")
    path = _kitchen_path(str(reference), scenario_file) if reference else None
    return yaml.safe_load(path.read_text()) if path is not None else None


def sweep_data(folder: Path) -> dict:
    """Everything the sweep page draws, read from the sweep's folder."""
    folder = Path(folder)
    summary = read_json(folder / "summary.json", "a sweep's summary") if (folder / "summary.json").is_file() else {}
    records = read_json_lines(folder / "cases.jsonl", "a sweep's results", ("id", "values")) \
        if (folder / "cases.jsonl").is_file() else []
    cases: list[dict[str, Any]] = []
    kitchen = None
    for record in records:
        if isinstance(record["id"], bool) or not isinstance(record["id"], int) or not isinstance(record["values"], dict):
            raise InputError(f"{folder / 'cases.jsonl'}: not a sweep's results: the record of id {record['id']!r} "
                             "has no whole-number id or no values")
    for record in sorted(records, key=lambda r: r["id"]):
        case = _case_folder(folder, record["id"])
        scenario_file = case / "scenario.yaml"
        scenario = (yaml.safe_load(scenario_file.read_text()) or {}) if scenario_file.is_file() else {}
        if kitchen is None and scenario:
            kitchen = _kitchen(scenario, scenario_file)
        page = case / "view.html"
        drawn = {k: v for k, v in record["values"].items() if "." in k}  # what the sweep varied
        cases.append({**{k: record.get(k) for k in ("id", "expect_met", "status", "reason", "slices", "poured",
                                                    "spilled", "retries", "sim_time_s", "wall_time_s")},
                      "values": drawn, "placed": _placed(scenario or record["values"]),
                      "page": page.relative_to(folder).as_posix() if page.is_file() else None})
    return {"name": summary.get("name", folder.name), "summary": summary, "cases": cases, "kitchen": kitchen}


def write_sweep_page(folder: Path) -> Path:
    """``folder/view.html`` for the sweep whose results are in ``folder``."""
    data = sweep_data(folder)
    met, count = data["summary"].get("met", 0), data["summary"].get("cases", len(data["cases"]))
    return write_page(Path(folder) / "view.html", f"sweep {data['name']}: {met}/{count}", "sweep.js", data)
