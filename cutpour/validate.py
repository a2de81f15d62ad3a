"""``bt-run validate``: check files, told apart by their top-level keys, and report every problem."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

from .compiler import TreeLibrary, compile_tree
from .knowledge import ObjectKnowledge
from .modelcheck import check_model
from .scenario import Kitchen, Scenario, check_scenario_references
from .diagnostics import Diagnostic, InputErrors, Location, did_you_mean
from .yamlsource import YMap, load_yaml, location_of

__all__ = ["Report", "validate_paths", "file_kind"]

_KINDS = {  # a key only that kind of file has
    "root": "tree",
    "surfaces": "kitchen",
    "task": "scenario",
    "shape": "object",
    "affordances": "object",
}


def file_kind(data: object) -> str | None:
    """``tree``, ``kitchen``, ``scenario`` or ``object``, from the top-level keys."""
    if isinstance(data, YMap):
        for key, kind in _KINDS.items():
            if key in data:
                return kind
    return None


@dataclass
class Report:
    files: int = 0
    problems: int = 0
    lines: list[str] = field(default_factory=list)

    def summary(self) -> str:
        if self.problems:
            return f"{self.problems} problem{'s' if self.problems != 1 else ''} in {self.files} file(s)"
        return f"{self.files} file(s) valid"


def _check(kind: str, data: YMap, path: Path, tree_folders: Sequence[str]) -> list[Diagnostic]:
    if kind == "tree":
        try:
            compile_tree(path, library=TreeLibrary([*tree_folders, path.parent]), placeholders=True)
        except InputErrors as errors:
            return errors.diagnostics
        return []
    model = {"object": ObjectKnowledge, "kitchen": Kitchen, "scenario": Scenario}[kind]
    checked, problems = check_model(model, data, str(path))
    if kind == "object" and checked is not None and checked.type != path.stem:
        problems.append(Diagnostic(location_of(data, "type") or Location(str(path)),
                                   f"the object type {checked.type!r} must match the file name",
                                   expected=path.stem))
    if kind == "scenario" and checked is not None:
        problems += check_scenario_references(checked, data, path, str(path))
    return problems


def _unknown_kind(data: object, name: str) -> Diagnostic:
    """Why the kind of a file cannot be told, with a near-miss key if there is one."""
    expected = "a tree (root:), an object (shape:), a scenario (task:) or a kitchen (surfaces:)"
    if isinstance(data, YMap):
        for key in data:
            near = did_you_mean(key, _KINDS)
            if near:
                return Diagnostic(location_of(data, key, of_key=True), f"cannot tell what kind of file this is: "
                                  f"unknown key {key!r}", expected=expected, suggestion=near)
    return Diagnostic(location_of(data) or Location(name, 1, 1), "not a cutpour file", expected=expected)


def _files(paths: Sequence[str]) -> list[Path]:
    found: list[Path] = []
    for raw in paths:
        path = Path(raw)
        found.extend(sorted(path.rglob("*.yaml")) if path.is_dir() else [path])
    return found


def validate_paths(paths: Sequence[str], tree_folders: Sequence[str] = ()) -> Report:
    """Check every file; a tree is compiled with its required parameters left open."""
    report = Report()
    for path in _files(paths):
        report.files += 1
        try:
            data = load_yaml(path, str(path))
            kind = file_kind(data)
            if kind is None:
                report.problems += 1
                report.lines.append(str(_unknown_kind(data, str(path))))
                continue
            problems = _check(kind, data, path, tree_folders)
            if problems:
                report.problems += len(problems)
                report.lines.extend(str(d) for d in problems)
            else:
                report.lines.append(f"{path}: valid {kind}")
        except InputErrors as errors:
            report.problems += len(errors.diagnostics)
            report.lines.extend(str(d) for d in errors.diagnostics)
    return report
