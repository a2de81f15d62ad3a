"""The cases of a sweep: each drawn from its own random stream (the sweep's seed and the case's
number), so that the same seed gives the same cases on any machine, in any order, on any
worker. A case that would be impossible (objects overlapping, off their surface, too close
together) is drawn again from the same stream; how often is counted.
"""

from __future__ import annotations

import copy
import re
from collections.abc import Container, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from shapely.geometry import Point, box
from shapely.geometry.base import BaseGeometry
from shapely.ops import unary_union

from cutpour.kinematics.reproducible import norm

from cutpour.files.sweep_file import Distribution, Sweep, plain, set_path

__all__ = ["Case", "NoPlace", "draw_case", "draw_cases", "standing_region", "STAND_CLEARANCE_M", "MAX_RESAMPLES"]

#: The free floor the robot needs beyond a surface's edge to stand at it (m): its base's depth.
STAND_CLEARANCE_M = 0.7
#: Why a case is impossible when its surface has no place to draw from.
NO_PLACE = "no place on the surface is far enough from its edges and in reach of one the robot stands at"
#: How many times an impossible case is drawn again before it is given up as impossible.
MAX_RESAMPLES = 200
#: Drawn numbers are rounded to this many decimals (0.1 mm, 0.0001 degree): the YAML a case is
#: written as, and so its run, is the same on every machine.
DECIMALS = 6


@dataclass
class Case:
    """One case of a sweep: its number, the values drawn for each varied path, the scenario
    they make (plain data), and how many draws were impossible before it."""

    id: int
    values: dict[str, Any]
    scenario: dict
    resampled: int = 0
    problem: str = ""  # why no possible case was found (then ``scenario`` is the last try)
    #: the key of the sweep file that problem comes from: a ``vary`` path, or
    #: ``constraints.min_distance`` ("" when none of them)
    problem_at: str = ""


def _round(value: Any) -> Any:
    if isinstance(value, (float, np.floating)):
        return round(float(value), DECIMALS)
    if isinstance(value, (int, np.integer)) and not isinstance(value, bool):
        return int(value)
    if isinstance(value, (list, tuple, np.ndarray)):
        return [_round(v) for v in value]
    return value


def standing_region(kitchen: Any, surface_name: str, margin: float, reach: float) -> BaseGeometry:
    """Where on ``surface_name`` an object's centre may be: ``margin`` from every edge, within
    ``reach`` of an edge the robot can stand at (the floor beyond it free, on the kitchen's
    floor, for STAND_CLEARANCE_M), outside the sink basin (by ``margin``)."""
    from cutpour.files.scene_checks import basin_outline, surface_outline

    surface = kitchen.surfaces[surface_name]
    top = surface_outline(surface.center, surface.size)
    x0, y0, x1, y1 = top.bounds
    d = STAND_CLEARANCE_M
    beyond = {"-x": box(x0 - d, y0, x0, y1), "+x": box(x1, y0, x1 + d, y1),
              "-y": box(x0, y0 - d, x1, y0), "+y": box(x0, y1, x1, y1 + d)}
    near = {"-x": box(x0, y0, x0 + reach, y1), "+x": box(x1 - reach, y0, x1, y1),
            "-y": box(x0, y0, x1, y0 + reach), "+y": box(x0, y1 - reach, x1, y1)}
    room = box(kitchen.floor.x[0], kitchen.floor.y[0], kitchen.floor.x[1], kitchen.floor.y[1]) \
        if kitchen.floor is not None else None
    blocked = [surface_outline(s.center, s.size) for n, s in kitchen.surfaces.items() if n != surface_name]
    blocked += [surface_outline(w.center, w.size) for w in kitchen.walls]
    bands = [near[side] for side, strip in beyond.items()
             if (room is None or strip.within(room.buffer(1e-9))) and not any(strip.intersection(b).area > 1e-9
                                                                              for b in blocked)]
    region = unary_union(bands).intersection(top.buffer(-margin)) if bands else top.buffer(-margin).buffer(-1e9)
    basin = basin_outline(kitchen)
    if basin is not None and kitchen.sink.surface == surface_name:
        region = region.difference(basin.buffer(margin))
    return region


class NoPlace(Exception):
    """No place on a surface is far enough from its edges and in reach of one the robot can
    stand at: every draw of the case would be impossible."""


class _Drawer:
    """Draws values for one case from its own stream."""

    def __init__(self, kitchen: Any):
        self.kitchen = kitchen
        self.regions: dict[tuple, BaseGeometry] = {}

    def draw(self, distribution: Distribution, rng: np.random.Generator) -> Any:
        kind = distribution.kind
        if kind == "uniform":
            low, high = distribution.uniform
            return _round(rng.uniform(np.array(low, dtype=float), np.array(high, dtype=float)))
        if kind == "normal":
            spec = distribution.normal
            return _round(rng.normal(np.array(spec.mean, dtype=float), np.array(spec.std, dtype=float)))
        if kind == "integers":
            low, high = distribution.integers
            return int(rng.integers(low, high + 1))
        if kind == "choice":
            options = distribution.options
            weights = getattr(distribution.choice, "weights", None)
            p = None if weights is None else np.array(weights, dtype=float) / float(sum(weights))
            return plain(options[int(rng.choice(len(options), p=p))])
        spec = distribution.on_surface
        key = (spec.surface, spec.margin, spec.reach)
        if key not in self.regions:
            self.regions[key] = standing_region(self.kitchen, *key)
        region = self.regions[key]
        if region.is_empty:
            raise NoPlace()
        x0, y0, x1, y1 = region.bounds
        for _ in range(10_000):
            point = rng.uniform([x0, y0], [x1, y1])
            if region.contains(Point(point)):
                return _round(point)
        raise NoPlace()


def _too_close(scenario: dict, min_distance: float) -> str:
    """Two objects whose centres are closer than ``min_distance`` (their names), or ""."""
    centres = {}
    for name, placed in (scenario.get("objects") or {}).items():
        if isinstance(placed, dict):
            at = placed.get("at") if placed.get("at") is not None else (placed.get("pose") or {}).get("xyz")
            if isinstance(at, list) and len(at) >= 2:
                centres[name] = np.array(at[:2], dtype=float)
    names = sorted(centres)
    for i, a in enumerate(names):
        for b in names[i + 1:]:
            gap = float(norm(centres[a] - centres[b]))
            if gap < min_distance:
                return f"the {a} and the {b} are {gap:.3f} m apart, closer than {min_distance} m"
    return ""


def _absolute(scenario: dict, folder: Path) -> dict:
    """The scenario with its relative references made absolute (it is written elsewhere)."""
    scenario = copy.deepcopy(scenario)
    for key in ("object_dirs", "tree_dirs"):
        if isinstance(scenario.get(key), list):
            scenario[key] = [str((folder / d).resolve()) if isinstance(d, str) else d for d in scenario[key]]
    kitchen = scenario.get("kitchen", "kitchen")
    if isinstance(kitchen, str):
        if kitchen.endswith((".yaml", ".yml")) or "/" in kitchen:
            scenario["kitchen"] = str((folder / kitchen).resolve())
        elif (folder / "kitchens" / f"{kitchen}.yaml").is_file():
            scenario["kitchen"] = str((folder / "kitchens" / f"{kitchen}.yaml").resolve())
    task = scenario.get("task")
    if isinstance(task, dict) and isinstance(task.get("tree"), str) and task["tree"].endswith((".yaml", ".yml")):
        task["tree"] = str((folder / task["tree"]).resolve())
    return scenario


def _problem(scenario: dict, base_path: Path) -> tuple[str, str]:
    """Why a case's scenario cannot run (its first problem), or "" when it can: the checks of a
    run, on the data as it is (its paths are absolute; ``base_path`` only names it)."""
    from cutpour.files.scenario import check_scenario

    loaded, problems = check_scenario(str(base_path), data=scenario)
    errors = [d for d in problems if d.is_error]
    if loaded is not None or not errors:
        return "", ""
    first = errors[0]
    return first.path, (f"{first.path}: " if first.path else "") + first.message + \
        (f" ({first.expected})" if first.expected else "")


def _varied_key(sweep: Sweep, path: str) -> str:
    """The ``vary`` key that the scenario's ``path`` (as a diagnostic writes it, ``faults[0].at``)
    lies at or below, the longest one; "" when none."""
    def written(key: str) -> str:  # a vary key's list indices as a diagnostic writes them
        return re.sub(r"\.(\d+)(?=\.|$)", r"[\1]", key)

    below = [k for k in sweep.vary if path == written(k) or path.startswith((written(k) + ".", written(k) + "["))]
    return max(below, key=len, default="")


def draw_case(sweep: Sweep, base: dict, base_path: Path, kitchen: Any, index: int,
              drawer: _Drawer | None = None) -> Case:
    """Case ``index`` of ``sweep`` (``base``, the scenario read from ``base_path``): drawn from
    the stream (seed, index), drawn again while it is impossible (at most MAX_RESAMPLES times)."""
    rng = np.random.default_rng([sweep.seed, index])
    drawer = drawer or _Drawer(kitchen)
    absolute = _absolute(base, base_path.parent)
    resampled, problem, problem_at = 0, "", ""
    for attempt in range(MAX_RESAMPLES + 1):
        scenario = copy.deepcopy(absolute)
        values: dict[str, Any] = {}
        try:
            for path, distribution in sweep.vary.items():
                values[path] = drawer.draw(distribution, rng)
                set_path(scenario, path, copy.deepcopy(values[path]))
        except NoPlace:
            problem, problem_at = NO_PLACE, path
            break
        scenario["name"] = f"{sweep.name}_{index}"
        problem = _too_close(scenario, sweep.constraints.min_distance) \
            if sweep.constraints and sweep.constraints.min_distance else ""
        if problem:
            problem_at = "constraints.min_distance"
        else:
            where, problem = _problem(scenario, base_path)
            problem_at = _varied_key(sweep, where)
        if not problem:
            return Case(index, values, scenario, resampled)
        resampled = attempt + 1
    return Case(index, values, scenario, resampled, problem=problem or "impossible", problem_at=problem_at)


def draw_cases(sweep: Sweep, base: dict, base_path: Path, kitchen: Any, count: int | None = None,
               skip: Container[int] = ()) -> Iterator[Case]:
    """Cases 0 to ``count`` (default: the sweep's), but those in ``skip`` (already run), one at
    a time as they are drawn: a sweep of many cases starts (and a dry run prints) at once."""
    drawer = _Drawer(kitchen)
    for i in range(count or sweep.cases):
        if i not in skip:
            yield draw_case(sweep, base, base_path, kitchen, i, drawer)

