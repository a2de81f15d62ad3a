"""Scenarios (scenarios/*.yaml) and kitchens (scenarios/kitchens/*.yaml): the models, and the
checks that span files (the kitchen exists and has the surface, the object types are known,
the task's tree exists and takes the parameters given).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import Field, model_validator

from cutpour.files.diagnostics import Diagnostic, InputErrors, Location, did_you_mean
from cutpour.files.faults import Fault
from cutpour.files.knowledge import Contents, ObjectKnowledge, Pose, builtin_objects_dir
from cutpour.files.modelcheck import Name, Strict, check_file, check_model
from cutpour.files.yamlsource import YMap, load_yaml, location_at

__all__ = [
    "Surface", "Box2D", "Sink", "Kitchen", "RobotPlacement", "Placement", "Task", "Range", "Expect", "Scenario",
    "builtin_scenarios_dir", "object_types", "LoadedScenario", "load_scenario", "check_scenario",
    "resolve_scenario", "known_object_files", "tool_problems",
]

Positive = Annotated[float, Field(gt=0)]
Vec2 = tuple[float, float]


def builtin_scenarios_dir() -> Path:
    return Path(str(resources.files("cutpour.scenarios")))


class Surface(Strict):
    """A worktop: the centre (x, y) and size (x, y) of its footprint, and the height of its top (m)."""

    center: Vec2
    size: tuple[Positive, Positive]
    height: Positive


class Box2D(Strict):
    """A wall or another obstacle: footprint centre and size, and height (m)."""

    center: Vec2
    size: tuple[Positive, Positive]
    height: Positive


class Sink(Strict):
    """A sink basin cut into a surface: its footprint and depth (m)."""

    surface: Name
    center: Vec2
    size: tuple[Positive, Positive]
    depth: Positive


class Floor(Strict):
    """The room's floor, a rectangle: where the robot can stand (x and y ranges, m)."""

    x: tuple[float, float]
    y: tuple[float, float]

    @model_validator(mode="after")
    def _ordered(self) -> "Floor":
        if self.x[0] >= self.x[1] or self.y[0] >= self.y[1]:
            raise ValueError("each range is [low, high] with low < high")
        return self


class Kitchen(Strict):
    """One kitchen file."""

    name: Name
    doc: str = ""
    floor: Floor | None = None  # the room; without one the floor has no end
    surfaces: Annotated[dict[Name, Surface], Field(min_length=1)]
    walls: list[Box2D] = []
    sink: Sink | None = None

    @model_validator(mode="after")
    def _sink_on_a_surface(self) -> "Kitchen":
        sink = self.sink
        if sink is None:
            return self
        if sink.surface not in self.surfaces:
            raise ValueError(f"the sink is on surface {sink.surface!r}, which the kitchen does not have")
        surface = self.surfaces[sink.surface]
        for axis, name in ((0, "x"), (1, "y")):
            low, high = surface.center[axis] - surface.size[axis] / 2, surface.center[axis] + surface.size[axis] / 2
            reach = (sink.center[axis] - sink.size[axis] / 2, sink.center[axis] + sink.size[axis] / 2)
            if reach[0] < low - 1e-9 or reach[1] > high + 1e-9:
                raise ValueError(f"the sink's basin reaches out of the {sink.surface} along {name} (the "
                                 f"{sink.surface} spans {low:.3f} to {high:.3f} m)")
        if sink.depth >= surface.height:
            raise ValueError(f"the sink ({sink.depth} m deep) must be shallower than the {sink.surface} is high "
                             f"({surface.height} m)")
        return self


class Base(Strict):
    xy: Vec2
    yaw_deg: float = 0.0


class RobotPlacement(Strict):
    base: Base
    torso: Annotated[float, Field(ge=0.0, le=0.31)] = 0.2


class Placement(Strict):
    """An object of the scene: on a surface at (x, y) turned by yaw, or at a full pose."""

    type: Name
    on: Name | None = None
    at: Vec2 | None = None
    yaw_deg: float = 0.0
    pose: Pose | None = None
    contents: Contents | None = None  # a container's contents, overriding its knowledge's

    @model_validator(mode="after")
    def _placed_once(self) -> "Placement":
        if self.pose is None and (self.on is None or self.at is None):
            raise ValueError("an object needs `on: SURFACE` with `at: [x, y]`, or a `pose: {xyz, rpy_deg}`")
        if self.pose is not None and (self.on is not None or self.at is not None):
            raise ValueError("give either `on` and `at`, or `pose`, not both")
        return self


class Task(Strict):
    tree: str
    with_: dict[str, Any] = Field(default_factory=dict, alias="with")


class Range(Strict):
    min: float | None = None
    max: float | None = None

    @model_validator(mode="after")
    def _ordered(self) -> "Range":
        if self.min is not None and self.max is not None and self.min > self.max:
            raise ValueError(f"min ({self.min}) is above max ({self.max})")
        if self.min is None and self.max is None:
            raise ValueError("give min, max or both")
        return self


class Fraction(Range):
    """A range of fractions (0 to 1): what a pour brought over."""

    min: Annotated[float, Field(ge=0, le=1)] | None = None
    max: Annotated[float, Field(ge=0, le=1)] | None = None


class AmountWithin(Strict):
    """What reached each pour's target is what its tree asked: within ``within`` (a fraction of
    the source's beads) or ``or_beads`` beads, whichever is more."""

    within: Annotated[float, Field(ge=0, le=1)] = 0.05
    or_beads: Annotated[int, Field(ge=0)] = 2


class AtMost(Strict):
    max: Annotated[float, Field(ge=0)]


class Expect(Strict):
    """What must have happened for the run to pass."""

    status: Literal["success", "failure", "timeout"] | None = None  # timeout: --max-seconds ran out
    slices: Range | None = None
    thickness_mm: Range | None = None
    poured: Fraction | None = None
    amount: AmountWithin | None = None
    spilled: AtMost | None = None
    retries: Range | None = None
    sim_time_s: AtMost | None = None


class Scenario(Strict):
    """One scenario file."""

    name: Name
    doc: str = ""
    kitchen: str = "kitchen"
    robot: RobotPlacement
    objects: dict[Name, Placement] = {}
    object_dirs: list[str] = []
    tree_dirs: list[str] = []
    task: Task
    faults: list[Fault] = []
    expect: Expect | None = None
    seed: Annotated[int, Field(ge=0)] = 0


def object_types(folders: list[Path]) -> dict[str, Path]:
    """Object type name -> file, from the folders in order, then cutpour's own objects/."""
    found: dict[str, Path] = {}
    for folder in [*folders, builtin_objects_dir()]:
        if folder.is_dir():
            for path in sorted(folder.glob("*.yaml")):
                found.setdefault(path.stem, path)
    return found


def _kitchen_path(reference: str, scenario_file: Path) -> Path | None:
    if reference.endswith((".yaml", ".yml")) or "/" in reference:
        path = (scenario_file.parent / reference).resolve()
        return path if path.is_file() else None
    for folder in (scenario_file.parent / "kitchens", builtin_scenarios_dir() / "kitchens"):
        path = folder / f"{reference}.yaml"
        if path.is_file():
            return path
    return None


@dataclass
class _References:
    """What the cross-file checks found and loaded (kept, so a run loads nothing twice)."""

    problems: list[Diagnostic]
    kitchen: Kitchen | None = None
    knowledge: dict[str, ObjectKnowledge] | None = None
    tree_path: Path | None = None
    tree_folders: list[Path] | None = None
    tree: Any = None  # the task's CompiledTree


def known_object_files(folders: list[Path]) -> tuple[dict[str, ObjectKnowledge], list[Diagnostic]]:
    """The object knowledge of every type the folders define (the first folder's file of a type
    wins), each file checked; and the problems of the files, including a ``cut.tool`` that names
    no type that is known, or one that is no tool."""
    from cutpour.files.knowledge import check_object_file

    types = object_types(folders)
    knowledge: dict[str, ObjectKnowledge] = {}
    documents: dict[str, Any] = {}
    problems: list[Diagnostic] = []
    for type_name, file in types.items():
        checked, data, errors = check_object_file(file)
        problems += errors
        if checked is not None:
            knowledge[type_name], documents[type_name] = checked, data
    for type_name, known in knowledge.items():
        problems += tool_problems(known, documents[type_name], str(types[type_name]), types, knowledge)
    return knowledge, problems


def tool_problems(known: ObjectKnowledge, data: Any, display: str, types: dict[str, Path],
                  knowledge: dict[str, ObjectKnowledge]) -> list[Diagnostic]:
    """A cut's ``tool`` names an object type that exists and is a tool (``cut_with``)."""
    if known.cut is None:
        return []
    where = location_at(data, ("cut", "tool")) or Location(display, 1, 1)
    tool = known.cut.tool
    if tool not in types:
        return [Diagnostic(where, f"the {known.type} is cut with {tool!r}, which is no known object type",
                           expected="one of " + ", ".join(sorted(types)), suggestion=did_you_mean(tool, types))]
    other = knowledge.get(tool)
    if other is not None and "cut_with" not in other.affordances:
        tools = sorted(t for t, k in knowledge.items() if "cut_with" in k.affordances)
        return [Diagnostic(where, f"the {known.type} is cut with the {tool}, which is no tool (no cut_with "
                           "affordance)", expected="one of " + (", ".join(tools) or "the tool types"),
                           suggestion=did_you_mean(tool, tools))]
    return []


def _references(scenario: Scenario, data: YMap, path: Path, display: str) -> _References:
    """The checks that need other files: kitchen, surfaces, object types and files, the scene's
    placements, the faults, and the task's tree with its parameters."""
    from cutpour.language.compiler import TreeLibrary, compile_tree
    from cutpour.language.nodes_registry import default_registry
    from cutpour.files.scene_checks import check_scene

    problems: list[Diagnostic] = []
    where = lambda *keys: location_at(data, keys) or Location(display, 1, 1)  # noqa: E731
    kitchen_file = _kitchen_path(scenario.kitchen, path)
    kitchen: Kitchen | None = None
    if kitchen_file is None:
        known = sorted({p.stem for folder in (path.parent / "kitchens", builtin_scenarios_dir() / "kitchens")
                        for p in folder.glob("*.yaml")})
        problems.append(Diagnostic(where("kitchen"), f"no kitchen {scenario.kitchen!r}",
                                   expected="a name in scenarios/kitchens/ or a path to a .yaml file",
                                   suggestion=did_you_mean(scenario.kitchen, known)))
    else:
        try:
            kitchen, errors = check_model(Kitchen, load_yaml(kitchen_file), str(kitchen_file))
            problems += errors
        except InputErrors as errors:
            problems += errors.diagnostics
    folders = [(path.parent / d).resolve() for d in scenario.object_dirs]
    for key, listed in (("object_dirs", scenario.object_dirs), ("tree_dirs", scenario.tree_dirs)):
        for i, folder in enumerate(listed):
            if not (path.parent / folder).is_dir():
                problems.append(Diagnostic(where(key, i), f"no folder {folder!r}" + (
                    " (from --objects)" if key == "object_dirs" and i >= len(data.get(key) or []) else ""),
                    expected=f"a folder, relative to {path.parent}"))
    types = object_types(folders)
    knowledge, object_problems = known_object_files(folders)
    problems += object_problems
    placed_ok = True
    for name, placed in scenario.objects.items():
        if placed.type not in types:
            placed_ok = False
            problems.append(Diagnostic(where("objects", name, "type"), f"unknown object type {placed.type!r}",
                                       expected=("one of " + ", ".join(types)) if types else "an objects/ file",
                                       suggestion=did_you_mean(placed.type, types)))
        if kitchen is not None and placed.on is not None and placed.on not in kitchen.surfaces:
            placed_ok = False
            problems.append(Diagnostic(where("objects", name, "on"), f"kitchen {kitchen.name!r} has no surface "
                                       f"{placed.on!r}", expected="one of " + ", ".join(kitchen.surfaces),
                                       suggestion=did_you_mean(placed.on, kitchen.surfaces)))
        elif placed.type in knowledge and placed.contents is not None \
                and knowledge[placed.type].shape.container is None:
            problems.append(Diagnostic(where("objects", name, "contents"), f"the {name} is a {placed.type}, which "
                                       "holds nothing: only a container has contents",
                                       expected="no contents, or a container type"))
    if kitchen is not None and placed_ok:
        problems += check_scene(scenario, kitchen, knowledge, where)
    registry = default_registry()  # one for the faults' leaf types and the task's tree
    problems += _fault_references(scenario, where, registry)
    tree_folders = [(path.parent / d).resolve() for d in scenario.tree_dirs]
    library = TreeLibrary(tree_folders)
    tree = scenario.task.tree
    tree_path = (path.parent / tree).resolve() if tree.endswith((".yaml", ".yml")) else library.names().get(tree)
    compiled = None
    if tree_path is None or not tree_path.is_file():
        problems.append(Diagnostic(where("task", "tree"), f"no tree {tree!r}",
                                   expected="a tree name or a path to a .yaml file",
                                   suggestion=did_you_mean(tree, library.names())))
    else:
        try:
            compiled = compile_tree(tree_path, scenario.task.with_, registry=registry, library=library,
                                    bindings_at=where("task", "with"))
        except InputErrors as errors:
            problems += errors.diagnostics
        else:
            problems += _object_arguments(scenario, compiled, registry, knowledge, where)
            problems += _pour_arguments(scenario, compiled, knowledge, where)
    return _References(problems, kitchen, knowledge, tree_path, tree_folders, compiled)


def _object_arguments(scenario: Scenario, compiled: Any, registry: Any, knowledge: dict[str, ObjectKnowledge],
                      where: Any) -> list[Diagnostic]:
    """Every parameter of type ``object`` names one of the scenario's objects, one that affords
    what the node needs (``resolve_cut`` an object to cut): reported at the task's binding when
    the value came from there, else at the node; the suggestion is a near name, else the only
    object that affords what is needed."""
    from cutpour.language.registry import BlackboardRef, Placeholder

    affords = {name: set(knowledge[p.type].affordances) for name, p in scenario.objects.items() if p.type in knowledge}
    uses: dict[str, list[tuple[Any, Any, str]]] = {}  # a literal value -> (node info, param, behaviour name)
    for behaviour in compiled.root.iterate():
        info = behaviour.cutpour
        node_type = registry.get(info.type)
        for name, value in info.params if node_type is not None else ():
            param = node_type.param(name)
            if param is not None and param.type == "object" and isinstance(value, str) \
                    and not isinstance(value, (BlackboardRef, Placeholder)):
                uses.setdefault(value, []).append((info, param, behaviour.name))
    bound = {value: param for param, value in compiled.bindings.items()
             if isinstance(value, str) and compiled.params.get(param) and compiled.params[param].type == "object"}
    problems: list[Diagnostic] = []
    for value, params in [(v, bound.get(v)) for v in dict.fromkeys([*bound, *uses])]:
        needed = {param.affordance for _, param, _ in uses.get(value, []) if param.affordance}
        fitting = [n for n, a in affords.items() if needed <= a]
        at_task = params is not None
        info, param, path = uses[value][0] if value in uses else (None, None, "")
        location = where("task", "with", params) if at_task else info.location
        subject = f"the task's {params!r}" if at_task else f"{info.type}.{param.name}"
        if value in scenario.objects and value not in affords:
            continue  # its object file is broken: reported with the file
        if value not in scenario.objects:
            near = did_you_mean(value, fitting) or did_you_mean(value, scenario.objects) or \
                (fitting[0] if len(fitting) == 1 else None)
            problems.append(Diagnostic(location, f"{subject} names {value!r}, which is not among the scenario's "
                                       "objects", path="" if at_task else path,
                                       expected=("one of " + ", ".join(fitting or scenario.objects))
                                       if scenario.objects
                                       else "an object the scenario places (it has none)", suggestion=near))
        elif not needed <= affords[value]:
            lacking = ", ".join(sorted(needed - affords[value]))
            problems.append(Diagnostic(location, f"{subject} names the {value}, a {scenario.objects[value].type}, "
                                       f"which does not afford {lacking}", path="" if at_task else path,
                                       expected=("one of " + ", ".join(fitting)) if fitting
                                       else f"an object that affords {lacking}",
                                       suggestion=fitting[0] if len(fitting) == 1 else None))
    return problems


def _pour_arguments(scenario: Scenario, compiled: Any, knowledge: dict[str, ObjectKnowledge],
                    where: Any) -> list[Diagnostic]:
    """A pour (a node with a ``source`` and a ``target``, and maybe an ``amount``) goes from one
    container into another, and asks for what the source holds: at least a bead of it, and no
    more beads than it holds."""
    from cutpour.language.registry import BlackboardRef, Placeholder

    def literal(value: Any) -> bool:
        return not isinstance(value, (BlackboardRef, Placeholder))

    problems: list[Diagnostic] = []
    said: set[tuple[str, str]] = set()
    for behaviour in compiled.root.iterate():
        params = dict(behaviour.cutpour.params)
        source, target = params.get("source"), params.get("target")
        if not isinstance(source, str) or not literal(source) or source not in scenario.objects:
            continue

        def at(key: str) -> Any:
            return where("task", "with", key) if key in compiled.bindings else behaviour.cutpour.location

        if source == target and ("into", source) not in said:
            said.add(("into", source))
            problems.append(Diagnostic(at("target"), f"a pour from the {source} into itself",
                                       expected="a target other than the source"))
        amount = params.get("amount")
        placed = scenario.objects[source]
        known = knowledge.get(placed.type)
        contents = placed.contents if placed.contents is not None else (known.contents if known else None)
        if amount is None or not literal(amount) or contents is None or ("amount", source) in said:
            continue
        held = contents.particles
        problem = None
        if isinstance(amount, dict) and isinstance(amount.get("particles"), int) and amount["particles"] > held:
            problem = f"asks for {amount['particles']} beads of the {source}, which holds {held}"
        elif isinstance(amount, (int, float)) and not isinstance(amount, bool) and 0 < amount * held < 1:
            problem = (f"asks for {amount:g} of the {source}'s {held} beads: less than one bead "
                       f"(at least {1 / held:.3g})")
        elif held == 0:
            problem = f"asks to pour from the {source}, which holds nothing"
        if problem:
            said.add(("amount", source))
            problems.append(Diagnostic(at("amount"), problem, expected=f"an amount of the {held} beads the "
                                       f"{source} holds: a fraction, or {{particles: N}} with N at most {held}"))
    return problems


def _fault_references(scenario: Scenario, where: Any, registry: Any) -> list[Diagnostic]:
    """A fault names objects of the scenario and leaf types that exist."""
    problems = []
    leaves = sorted(name for name, entry in registry.types.items() if entry.kind == "leaf")
    for i, fault in enumerate(scenario.faults):
        names = [fault.object] if hasattr(fault, "object") else list(getattr(fault, "objects", []))
        for name in names:
            if name not in scenario.objects:
                problems.append(Diagnostic(where("faults", i, "object"), f"the {fault.kind} fault names {name!r}, "
                                           "which is not among the scenario's objects",
                                           expected="one of " + ", ".join(scenario.objects),
                                           suggestion=did_you_mean(name, scenario.objects)))
        at = getattr(fault, "at", None)
        if at is not None and at.node is not None and at.node not in leaves:
            problems.append(Diagnostic(where("faults", i, "at", "node"), f"no leaf type {at.node!r}",
                                       expected="a leaf type (bt-run nodes lists them)",
                                       suggestion=did_you_mean(at.node, leaves)))
    return problems



@dataclass
class LoadedScenario:
    """A scenario with everything it refers to, checked."""

    path: Path
    scenario: Scenario
    kitchen: Kitchen
    knowledge: dict[str, ObjectKnowledge]
    tree_path: Path
    tree_folders: list[Path]
    tree: Any  # the task's CompiledTree, compiled (and checked) once, not yet ticked


def resolve_scenario(reference: str) -> Path:
    """A scenario path, or the name of a built-in scenario ("bread_island")."""
    path = Path(reference)
    if path.is_file():
        return path
    for folder in (builtin_scenarios_dir(), builtin_scenarios_dir() / "faults"):
        builtin = folder / f"{reference}.yaml"
        if builtin.is_file():
            return builtin
    known = sorted(p.stem for p in [*builtin_scenarios_dir().glob("*.yaml"),
                                    *(builtin_scenarios_dir() / "faults").glob("*.yaml")])
    expected = "a path to a .yaml file" + (f" or one of {', '.join(known)}" if known else "")
    raise InputErrors([Diagnostic(Location(reference), f"no scenario file or built-in scenario {reference!r}",
                                  expected=expected, suggestion=did_you_mean(reference, known))])


def check_scenario(reference: str, extra_object_dirs: Sequence[str] = (), data: Any = None
                   ) -> tuple[LoadedScenario | None, list[Diagnostic]]:
    """A scenario and every file it pulls in, with exactly the checks of a run: (the loaded
    scenario, or None when anything is wrong; every problem found). ``data`` is the scenario
    file's document when it has been read already."""
    path = resolve_scenario(reference).resolve()
    display = reference if Path(reference).is_file() else str(path)
    scenario, data, problems = check_file(Scenario, path, display, data)
    if scenario is None:
        return None, problems
    if extra_object_dirs:
        scenario = scenario.model_copy(update={"object_dirs": [*scenario.object_dirs,
                                                               *[str(Path(d).resolve()) for d in extra_object_dirs]]})
    found = _references(scenario, data, path, display)
    if found.problems:
        return None, found.problems
    return LoadedScenario(path, scenario, found.kitchen, found.knowledge, found.tree_path, found.tree_folders,
                          found.tree), []


def load_scenario(reference: str, extra_object_dirs: Sequence[str] = ()) -> LoadedScenario:
    """Load and check a scenario and the kitchen, objects and tree it names (InputErrors if not)."""
    loaded, problems = check_scenario(reference, extra_object_dirs)
    if loaded is None:
        raise InputErrors(problems)
    return loaded
