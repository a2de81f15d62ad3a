"""Sweep files (sweeps/*.yaml): one base scenario, the values to vary, how many cases.

A sweep is checked like every other file, each problem with file:line:column: its keys, each
distribution, and each dotted path against the base scenario (the path must lead somewhere
that exists, list indices included, also after an earlier ``choice`` replaced what is above
it). The cases themselves are drawn by :mod:`cutpour.files.sampling`.
"""

from __future__ import annotations

import copy
import math
from pathlib import Path
from typing import Annotated, Any

from pydantic import Field, model_validator

from cutpour.files.arguments import MAX_CASES
from cutpour.files.diagnostics import Diagnostic, InputErrors, Location, did_you_mean
from cutpour.files.modelcheck import Name, Strict, check_file
from cutpour.files.yamlsource import YMap, load_yaml, location_at, location_of

__all__ = ["Sweep", "Distribution", "OnSurface", "Constraints", "SweepExpect", "load_sweep", "check_sweep",
           "builtin_sweeps_dir", "resolve_sweep", "set_path", "get_path", "plain", "DISTRIBUTIONS"]

DISTRIBUTIONS = ("uniform", "normal", "choice", "integers", "on_surface")


def builtin_sweeps_dir() -> Path:
    from importlib import resources

    return Path(str(resources.files("cutpour.sweeps")))


class OnSurface(Strict):
    """An object's centre uniform over the part of ``surface`` at least ``margin`` from every
    edge, within ``reach`` of an edge the robot can stand at, outside the sink basin (m)."""

    surface: Name
    margin: Annotated[float, Field(ge=0)] = 0.1
    reach: Annotated[float, Field(gt=0)] = 0.5


class Normal(Strict):
    mean: float | list[float]
    std: Annotated[float, Field(ge=0)] | list[Annotated[float, Field(ge=0)]]


class Weighted(Strict):
    values: Annotated[list[Any], Field(min_length=1)]
    weights: list[Annotated[float, Field(ge=0)]] | None = None

    @model_validator(mode="after")
    def _weights_match(self) -> "Weighted":
        if self.weights is not None:
            if len(self.weights) != len(self.values):
                raise ValueError(f"{len(self.weights)} weights for {len(self.values)} values")
            if sum(self.weights) <= 0:
                raise ValueError("the weights add up to nothing")
            if not math.isfinite(sum(self.weights)):
                raise ValueError("the weights add up to more than a number can hold: they are relative, "
                                 "so smaller ones say the same")
        return self


class Distribution(Strict):
    """Exactly one of: ``uniform: [low, high]`` (numbers, or two corners of a box: lists),
    ``normal: {mean, std}``, ``choice: [values...]`` (or ``{values, weights}``),
    ``integers: [low, high]`` (both included), ``on_surface: {surface, margin, reach}``."""

    uniform: tuple[float, float] | tuple[list[float], list[float]] | None = None
    normal: Normal | None = None
    choice: Annotated[list[Any], Field(min_length=1)] | Weighted | None = None
    integers: tuple[int, int] | None = None
    on_surface: OnSurface | None = None

    @model_validator(mode="after")
    def _exactly_one(self) -> "Distribution":
        given = [k for k in DISTRIBUTIONS if getattr(self, k) is not None]
        if len(given) != 1:
            raise ValueError(f"a distribution is exactly one of {', '.join(DISTRIBUTIONS)}; found {given or 'none'}")
        if self.uniform is not None:
            low, high = self.uniform
            if isinstance(low, list) != isinstance(high, list) or (isinstance(low, list) and len(low) != len(high)):
                raise ValueError("uniform: [low, high] with numbers, or two corners of the same size")
            if any(a > b for a, b in zip(low if isinstance(low, list) else [low], high if isinstance(high, list)
                                         else [high])):
                raise ValueError("uniform: every low is at most its high")
        if self.integers is not None and self.integers[0] > self.integers[1]:
            raise ValueError("integers: [low, high] with low <= high")
        if self.normal is not None and isinstance(self.normal.mean, list) != isinstance(self.normal.std, list):
            raise ValueError("normal: mean and std are both numbers or both lists")
        return self

    @property
    def kind(self) -> str:
        return next(k for k in DISTRIBUTIONS if getattr(self, k) is not None)

    @property
    def options(self) -> list[Any]:
        """A choice's values."""
        choice = self.choice
        return choice.values if isinstance(choice, Weighted) else list(choice or [])


class Constraints(Strict):
    min_distance: Annotated[float, Field(ge=0)] | None = None  # between the centres of any two objects (m)


class Rate(Strict):
    min: Annotated[float, Field(ge=0, le=1)] | None = None
    max: Annotated[float, Field(ge=0, le=1)] | None = None


class SweepExpect(Strict):
    success_rate: Rate | None = None


class Sweep(Strict):
    """One sweep file."""

    name: Name
    doc: str = ""
    scenario: str
    cases: Annotated[int, Field(ge=1, le=MAX_CASES)]
    seed: Annotated[int, Field(ge=0)] = 0
    vary: dict[str, Distribution] = {}
    constraints: Constraints | None = None
    expect: SweepExpect | None = None


def plain(node: Any) -> Any:
    """A loaded YAML value as plain dicts and lists (deep copy)."""
    if isinstance(node, dict):
        return {k: plain(v) for k, v in node.items()}
    if isinstance(node, list):
        return [plain(v) for v in node]
    return copy.copy(node)


def _step(node: Any, part: str) -> tuple[bool, Any]:
    if isinstance(node, dict):
        return (part in node), node.get(part)
    if isinstance(node, list) and part.lstrip("-").isdigit() and -len(node) <= int(part) < len(node):
        return True, node[int(part)]
    return False, None


def get_path(doc: Any, path: str) -> Any:
    node = doc
    for part in path.split("."):
        found, node = _step(node, part)
        if not found:
            raise KeyError(path)
    return node


def set_path(doc: Any, path: str, value: Any) -> None:
    """Set ``doc``'s value at a dotted path (list indices as numbers); the last key of a mapping
    may be new, every step before it must exist."""
    parts = path.split(".")
    node = doc
    for part in parts[:-1]:
        found, node = _step(node, part)
        if not found:
            raise KeyError(path)
    last = parts[-1]
    if isinstance(node, dict):
        node[last] = value
    elif isinstance(node, list) and last.lstrip("-").isdigit() and -len(node) <= int(last) < len(node):
        node[int(last)] = value
    else:
        raise KeyError(path)


def _path_problem(docs: list[Any], path: str) -> str | None:
    """Why ``path`` leads nowhere in one of the possible scenarios (None when it leads somewhere)."""
    parts = path.split(".")
    for doc in docs:
        node = doc
        for depth, part in enumerate(parts):
            last = depth == len(parts) - 1
            found, child = _step(node, part)
            if found:
                node = child
                continue
            if last and isinstance(node, dict):
                break  # a new key of a mapping that exists
            where = ".".join(parts[:depth]) or "the scenario"
            if isinstance(node, dict):
                near = did_you_mean(part, [str(k) for k in node])
                return f"{where} has no {part!r}" + (f"; did you mean {near!r}?" if near else "")
            if isinstance(node, list):
                return f"{where} is a list of {len(node)}: no item {part}"
            return f"{where} is a single value: nothing below it"
    return None


def resolve_sweep(reference: str) -> Path:
    path = Path(reference)
    if path.is_file():
        return path
    builtin = builtin_sweeps_dir() / f"{reference}.yaml"
    if builtin.is_file():
        return builtin
    known = sorted(p.stem for p in builtin_sweeps_dir().glob("*.yaml"))
    raise InputErrors([Diagnostic(Location(reference), f"no sweep file or built-in sweep {reference!r}",
                                  expected="a path to a .yaml file or one of " + ", ".join(known),
                                  suggestion=did_you_mean(reference, known))])


def check_sweep(path: Path, display: str, data: Any = None) -> tuple[Any, list[Diagnostic]]:
    """(the sweep with its base scenario loaded, or None; every problem): the file's model, its
    base scenario (checked as a run checks it), and every dotted path of ``vary``."""
    from cutpour.files.scenario import check_scenario, resolve_scenario

    sweep, data, problems = check_file(Sweep, path, display, data)
    if sweep is None:
        return None, problems
    where = (lambda *keys: location_at(data, keys) or Location(display, 1, 1))  # noqa: E731
    reference = sweep.scenario
    candidate = (path.parent / reference) if reference.endswith((".yaml", ".yml")) else None
    try:
        scenario_path = candidate.resolve() if candidate is not None and candidate.is_file() \
            else resolve_scenario(reference).resolve()
    except InputErrors as errors:
        return None, [Diagnostic(where("scenario"), errors.diagnostics[0].message,
                                 expected=errors.diagnostics[0].expected, suggestion=errors.diagnostics[0].suggestion)]
    loaded, scenario_problems = check_scenario(str(scenario_path))
    if loaded is None:
        return None, [Diagnostic(where("scenario"), f"the base scenario is not valid: {d}") for d in scenario_problems]
    base = plain(load_yaml(scenario_path))
    docs = [base]
    for key, distribution in sweep.vary.items():
        problem = _path_problem(docs, key)
        if problem:
            problems.append(Diagnostic(_key_location(data, key) or where("vary"), f"vary {key!r}: {problem}",
                                       expected="a dotted path into the scenario (objects.bread.at, faults.0.at.start)"))
            continue
        if distribution.kind == "on_surface":
            surface = distribution.on_surface.surface
            if surface not in loaded.kitchen.surfaces:
                problems.append(Diagnostic(where("vary", key, "on_surface", "surface"),
                                           f"kitchen {loaded.kitchen.name!r} has no surface {surface!r}",
                                           expected="one of " + ", ".join(loaded.kitchen.surfaces),
                                           suggestion=did_you_mean(surface, loaded.kitchen.surfaces)))
        if distribution.kind == "choice":  # any option may replace what the paths below it go into
            grown = []
            for doc in docs:
                for option in distribution.options:
                    copied = copy.deepcopy(doc)
                    set_path(copied, key, plain(option))
                    grown.append(copied)
            docs = grown[:64]  # enough to check the paths below a choice; bounded
    if problems:
        return None, problems
    from cutpour.files.sampling import MAX_RESAMPLES

    first = _no_case_drawn(sweep, base, scenario_path, loaded.kitchen)
    if first is not None:
        count = min(sweep.cases, CASES_DRAWN_TO_VALIDATE)
        message = f"no case can be drawn: each of the first {count} was impossible in {MAX_RESAMPLES + 1} draws; " \
                  f"the first: {first.problem}"
        return None, [Diagnostic(_blamed(data, first.problem_at) or where("vary"), message)]
    return (sweep, scenario_path, base, loaded), []


def _blamed(data: Any, key: str) -> Location | None:
    """Where in the sweep file ``key`` (a ``vary`` path, or ``constraints.min_distance``) is."""
    if key == "constraints.min_distance":
        return location_at(data, ("constraints", "min_distance"))
    return _key_location(data, key) if key else None


#: How many of a sweep's first cases validation draws to find one that can run: a sweep whose
#: values can never make a case that runs is refused before any case does (a case is drawn
#: again up to sampling.MAX_RESAMPLES times before it counts as impossible).
CASES_DRAWN_TO_VALIDATE = 3


def _no_case_drawn(sweep: Sweep, base: dict, scenario_path: Path, kitchen: Any) -> Any:
    """The first case, when none of the first few can be drawn (each impossible); else None."""
    from cutpour.files.sampling import draw_case

    first = None
    for index in range(min(sweep.cases, CASES_DRAWN_TO_VALIDATE)):
        case = draw_case(sweep, base, scenario_path, kitchen, index)
        if not case.problem:
            return None
        first = first or case
    return first


def _key_location(data: Any, key: str) -> Location | None:
    vary = data.get("vary") if isinstance(data, YMap) else None
    return location_of(vary, key, of_key=True) if isinstance(vary, YMap) and key in vary else None


def load_sweep(reference: str) -> tuple[Sweep, Path, Path, dict, Any]:
    """(the sweep, its file, its base scenario's file, that scenario as plain data, the base
    scenario loaded and checked); InputErrors when anything is wrong."""
    path = resolve_sweep(reference).resolve()
    checked, problems = check_sweep(path, reference if Path(reference).is_file() else str(path))
    if checked is None:
        raise InputErrors(problems)
    sweep, scenario_path, base, loaded = checked
    return sweep, path, scenario_path, base, loaded
