"""``bt-run validate``: check files, told apart by their top-level keys, and report every problem."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

from cutpour.language.compiler import TreeLibrary, compile_tree
from cutpour.files.diagnostics import Diagnostic, InputErrors, Location, did_you_mean
from cutpour.files.knowledge import check_object_file
from cutpour.files.modelcheck import check_model
from cutpour.files.scenario import Kitchen, check_scenario, known_object_files, object_types, resolve_scenario, tool_problems
from cutpour.files.yamlsource import YMap, load_yaml, location_of

__all__ = ["Report", "validate_paths", "file_kind"]

_KINDS = {  # a key only that kind of file has
    "vary": "sweep",
    "cases": "sweep",
    "root": "tree",
    "surfaces": "kitchen",
    "task": "scenario",
    "shape": "object",
    "affordances": "object",
}
#: Keys that tell a kind when its defining key is missing (a scenario without its task is a
#: scenario to report "task: Field required" for, not a file of no kind).
_LIKELY = {
    "params": "tree", "walls": "kitchen", "sink": "kitchen", "robot": "scenario", "objects": "scenario",
    "expect": "scenario", "faults": "scenario", "object_dirs": "scenario", "tree_dirs": "scenario",
    "mass": "object", "cut": "object", "tool": "object", "contents": "object", "pour": "object", "poses": "object",
}


def file_kind(data: object) -> str | None:
    """``tree``, ``kitchen``, ``scenario`` or ``object``, from the top-level keys."""
    if isinstance(data, YMap):
        for table in (_KINDS, _LIKELY):
            for key, kind in table.items():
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


def _check(kind: str, data: YMap, path: Path, display: str, tree_folders: Sequence[str],
           object_dirs: Sequence[str]) -> list[Diagnostic]:
    """The checks of one file: for a scenario, exactly the checks of a run of it."""
    if kind == "tree":
        library = TreeLibrary([*tree_folders, path.parent])
        library.add_document(path, data, display)
        try:
            compile_tree(path, library=library, placeholders=True)
        except InputErrors as errors:
            return errors.diagnostics + library.warnings
        return library.warnings
    if kind == "scenario":
        loaded, problems = check_scenario(display, object_dirs, data=data)
        return problems + (loaded.tree.warnings if loaded is not None else [])
    if kind == "sweep":
        from cutpour.files.sweep_file import check_sweep

        return check_sweep(path, display, data)[1]
    if kind == "object":
        checked, data, problems = check_object_file(path, display)
        if checked is not None:
            folders = [path.parent, *(Path(d) for d in object_dirs)]
            problems += tool_problems(checked, data, display, object_types(folders), known_object_files(folders)[0])
        return problems
    return check_model(Kitchen, data, display)[1]


def _unknown_kind(data: object, name: str) -> Diagnostic:
    """Why the kind of a file cannot be told, with a near-miss key if there is one."""
    expected = "a tree (root:), an object (shape:), a scenario (task:), a kitchen (surfaces:) or a sweep (vary:)"
    if isinstance(data, YMap):
        for key in data:
            near = did_you_mean(key, _KINDS)
            if near:
                return Diagnostic(location_of(data, key, of_key=True), f"cannot tell what kind of file this is: "
                                  f"unknown key {key!r}", expected=expected, suggestion=near)
    return Diagnostic(location_of(data) or Location(name, 1, 1), "not a cutpour file", expected=expected)


def _files(paths: Sequence[str], tree_folders: Sequence[str]) -> tuple[list[tuple[Path, str]], list[Diagnostic]]:
    """(file, the name it is shown by) for every path: a file, every *.yaml under a folder, a
    built-in scenario's name (as ``bt-run NAME`` takes it), or a tree's name."""
    found: list[tuple[Path, str]] = []
    problems: list[Diagnostic] = []
    for raw in paths:
        path = Path(raw)
        if path.is_dir():
            inside = sorted(path.rglob("*.yaml"))
            if not inside:
                problems.append(Diagnostic(Location(raw), "no *.yaml file in this folder",
                                           expected="a folder of trees, objects, scenarios or kitchens"))
            found.extend((p, str(p)) for p in inside)
        elif path.is_file():
            found.append((path, raw))
        else:
            tree = TreeLibrary(list(tree_folders)).names().get(raw)
            try:
                scenario = resolve_scenario(raw)
            except InputErrors as errors:
                if tree is None:
                    problems += [Diagnostic(d.location, f"no file, folder, built-in scenario or tree {raw!r}",
                                            expected=d.expected, suggestion=d.suggestion) for d in errors.diagnostics]
                    continue
                scenario = None
            found.append((scenario, str(scenario)) if scenario is not None else (tree, str(tree)))
    return found, problems


def validate_paths(paths: Sequence[str], tree_folders: Sequence[str] = (), object_dirs: Sequence[str] = ()) -> Report:
    """Check every file; a tree is compiled with its required parameters left open."""
    report = Report()
    files, missing = _files(paths, tree_folders)
    report.problems += len(missing)
    report.lines.extend(str(d) for d in missing)
    for path, display in files:
        report.files += 1
        try:
            data = load_yaml(path, display)
            kind = file_kind(data)
            if kind is None:
                report.problems += 1
                report.lines.append(str(_unknown_kind(data, display)))
                continue
            found = _check(kind, data, path, display, tree_folders, object_dirs)
            problems = [d for d in found if d.is_error]
            report.lines.extend(str(d) for d in found)  # problems, and warnings
            report.problems += len(problems)
            if not problems:
                report.lines.append(f"{display}: valid {kind}")
        except InputErrors as errors:
            report.problems += len(errors.diagnostics)
            report.lines.extend(str(d) for d in errors.diagnostics)
    return report
