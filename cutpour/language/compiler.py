"""The tree compiler: YAML tree files to py_trees trees, every problem reported with its place.

A tree file has ``name``, ``doc``, ``params`` and ``root``; a node is a one-key mapping
(node type: parameters). The compiler checks each node against its declared parameters,
substitutes ``$param`` from the tree's bound parameters, turns ``"{key}"`` into blackboard
reads in the namespace of the enclosing subtree instance, expands ``subtree`` nodes (their
files found by name in the tree folders or by a path relative to the including file), and
names every node by its path, so renderings are identical from run to run. It collects all
problems and raises them together (:class:`~cutpour.files.diagnostics.InputErrors`).
"""

from __future__ import annotations

import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from importlib import resources
from pathlib import Path
from typing import Any

import py_trees

from cutpour.language.contracts import check_blackboard
from cutpour.files.diagnostics import Diagnostic, Diagnostics, InputErrors, Location, did_you_mean
from cutpour.language.registry import (KEY_PATTERN, REQUIRED, TYPE_WORDS, BlackboardRef, NodeType, Param, Placeholder, Registry,
                       check_value, params_of)
from cutpour.files.yamlsource import YMap, YSeq, load_yaml, location_of

__all__ = ["TreeLibrary", "TreeFile", "TreeParam", "NodeInfo", "CompiledTree", "compile_tree", "builtin_trees_dir"]

_TREE_KEYS = ("name", "doc", "params", "root")
#: The most nodes from a compiled tree's root to a leaf, subtrees' included: deeper trees are
#: refused (rendering, checking and ticking them walk the tree recursively).
MAX_TREE_DEPTH = 200
_PARAM_KEYS = ("required", "default", "type", "doc")
_PARAM_REF = re.compile(r"^\$([A-Za-z_][A-Za-z0-9_]*)$")
_BLACKBOARD_REF = re.compile(r"^\{(" + KEY_PATTERN + r")\}$")
_BRACED = re.compile(r"^\{.*\}$", re.DOTALL)  # meant as a blackboard read, whether or not its key is one
_TYPE_WORDS = TYPE_WORDS


def builtin_trees_dir() -> Path:
    """The trees shipped with cutpour (package data)."""
    return Path(str(resources.files("cutpour.trees")))


def _describe(value: Any) -> str:
    if isinstance(value, BlackboardRef):
        return f"blackboard {value}"
    if isinstance(value, str):
        return repr(value)
    if isinstance(value, bool):
        return "true" if value else "false"
    if value is None:
        return "null"
    if isinstance(value, (dict, list)):
        return f"a {'mapping' if isinstance(value, dict) else 'list'}"
    return repr(value)


@dataclass(frozen=True)
class TreeParam:
    """A parameter a tree file declares."""

    name: str
    default: Any = REQUIRED
    type: str = "any"
    doc: str = ""
    location: Location | None = None

    @property
    def required(self) -> bool:
        return self.default is REQUIRED


@dataclass
class TreeFile:
    """A parsed tree file (header checked, nodes not yet compiled)."""

    path: Path
    display: str
    name: str
    doc: str
    params: dict[str, TreeParam]
    data: YMap


@dataclass(frozen=True)
class NodeInfo:
    """What a compiled behaviour came from, for rendering, traces and reports."""

    type: str
    label: str
    path: str
    params: tuple[tuple[str, Any], ...]
    location: Location
    subtree: str = ""  # the tree file this node is the root of, when expanded from a subtree
    origin: str = "cutpour"  # who registered its node type (a plug-in's distribution)


class TreeLibrary:
    """Where tree files are found by name: extra folders first, then cutpour's own."""

    def __init__(self, folders: Sequence[str | Path] = (), include_builtin: bool = True):
        self.folders = [Path(f) for f in folders]
        if include_builtin:
            self.folders.append(builtin_trees_dir())
        self._cache: dict[Path, TreeFile] = {}
        self.warnings: list[Diagnostic] = []  # what is valid but likely not meant, once per file

    def names(self) -> dict[str, Path]:
        found: dict[str, Path] = {}
        for folder in self.folders:
            if folder.is_dir():
                for path in sorted(folder.glob("*.yaml")):
                    found.setdefault(path.stem, path)
        return found

    def resolve(self, reference: str, including: Path | None) -> Path | None:
        """A tree name ("pick_up": next to the including file, then in the folders) or a path
        ("my/pick.yaml", relative to the including file)."""
        if reference.endswith((".yaml", ".yml")) or "/" in reference:
            base = including.parent if including is not None else Path.cwd()
            path = (base / reference).resolve()
            return path if path.is_file() else None
        if including is not None and (including.parent / f"{reference}.yaml").is_file():
            return (including.parent / f"{reference}.yaml").resolve()
        return self.names().get(reference)

    def add_document(self, path: Path, data: Any, display: str) -> None:
        """A tree file already read (``bt-run validate`` reads every file to tell its kind): its
        header checked and kept, so that compiling it reads it no second time."""
        tree = parse_tree_header(data, path.resolve(), display, Diagnostics())
        if tree is not None:
            self._remember(tree)

    def load(self, path: Path, diagnostics: Diagnostics, display: str | None = None) -> TreeFile | None:
        path = path.resolve()
        if path in self._cache:
            return self._cache[path]
        display = display or _display(path)
        try:
            data = load_yaml(path, display)
        except InputErrors as errors:
            diagnostics.extend(errors.diagnostics)
            return None
        tree = parse_tree_header(data, path, display, diagnostics)
        if tree is not None:
            self._remember(tree)
        return tree

    def _remember(self, tree: TreeFile) -> None:
        self._cache[tree.path] = tree
        if tree.name != tree.path.stem:
            self.warnings.append(Diagnostic(
                location_of(tree.data, "name") or Location(tree.display, 1, 1),
                f"the tree is named {tree.name!r} in a file named {tree.path.name}: subtrees and scenarios find a "
                f"tree by its file name ({tree.path.stem!r}), renderings and traces show its name",
                expected=f"name: {tree.path.stem}", severity="warning"))


def _display(path: Path) -> str:
    try:
        return str(path.relative_to(Path.cwd()))
    except ValueError:
        builtin = builtin_trees_dir()
        try:
            return "trees/" + str(path.relative_to(builtin))
        except ValueError:
            return str(path)


def parse_tree_header(data: Any, path: Path, display: str, diagnostics: Diagnostics) -> TreeFile | None:
    """Check a tree file's top level: its keys, name, doc and declared parameters."""
    top = Location(display, 1, 1)
    if not isinstance(data, YMap):
        diagnostics.add(location_of(data) or top, "a tree file must be a mapping", expected="name, doc, params, root",
                        found=_describe(data))
        return None
    ok = True
    for key in data:
        if key not in _TREE_KEYS:
            diagnostics.add(location_of(data, key, of_key=True), f"unknown key {key!r} in a tree file",
                            expected=", ".join(_TREE_KEYS), suggestion=did_you_mean(key, _TREE_KEYS))
            ok = False
    name = data.get("name")
    if not isinstance(name, str) or not name:
        diagnostics.add(location_of(data, "name") if "name" in data else top, "a tree needs a name",
                        expected="a string", found=_describe(name) if "name" in data else "nothing")
        ok = False
    doc = data.get("doc", "")
    if not isinstance(doc, str):
        diagnostics.add(location_of(data, "doc"), "doc must be text", expected="a string", found=_describe(doc))
        ok = False
    if "root" not in data:
        diagnostics.add(top, "a tree needs a root node", expected="root: {sequence: {children: [...]}}")
        ok = False
    params = _parse_params(data.get("params"), data, display, diagnostics)
    if params is None or not ok:
        return None
    return TreeFile(path, display, name, doc, params, data)


def _parse_params(raw: Any, data: YMap, display: str, diagnostics: Diagnostics) -> dict[str, TreeParam] | None:
    if raw is None:
        return {}
    if not isinstance(raw, YMap):
        diagnostics.add(location_of(data, "params"), "params must map names to declarations",
                        expected="object: {required: true}", found=_describe(raw))
        return None
    params: dict[str, TreeParam] = {}
    ok = True
    for name, decl in raw.items():
        where = location_of(raw, name, of_key=True)
        if not isinstance(name, str) or not re.match(r"^[A-Za-z_][A-Za-z0-9_]*$", name):
            diagnostics.add(where, f"parameter name {name!r} is not an identifier", expected="letters, digits, _")
            ok = False
            continue
        if decl is None:
            decl = YMap()
            decl.location, decl.key_locations, decl.value_locations = where, {}, {}
        if not isinstance(decl, YMap):
            diagnostics.add(location_of(raw, name), f"parameter {name!r} needs a declaration",
                            expected="{required: true} or {default: VALUE}", found=_describe(decl))
            ok = False
            continue
        for key in decl:
            if key not in _PARAM_KEYS:
                diagnostics.add(location_of(decl, key, of_key=True), f"unknown key {key!r} in parameter {name!r}",
                                expected=", ".join(_PARAM_KEYS), suggestion=did_you_mean(key, _PARAM_KEYS))
                ok = False
        kind = decl.get("type", "any")
        if not isinstance(kind, str) or kind not in _TYPE_WORDS:
            diagnostics.add(location_of(decl, "type"), f"unknown type {kind!r} for parameter {name!r}",
                            expected=", ".join(_TYPE_WORDS), suggestion=did_you_mean(kind, _TYPE_WORDS))
            ok = False
            kind = "any"
        required = decl.get("required", False)
        if not isinstance(required, bool):
            diagnostics.add(location_of(decl, "required"), "required must be true or false", found=_describe(required))
            ok = False
        if required and "default" in decl:
            diagnostics.add(location_of(decl, "default", of_key=True),
                            f"parameter {name!r} is required and has a default", expected="one of the two")
            ok = False
        default = REQUIRED if required else decl.get("default")
        if not required and "default" not in decl:
            diagnostics.add(where, f"parameter {name!r} needs `required: true` or a default")
            ok = False
        params[name] = TreeParam(name, default, kind, str(decl.get("doc", "")), where)
    return params if ok else None


@dataclass
class BuildContext:
    """Handed to every node type's builder."""

    registry: Registry
    namespace: str


@dataclass
class _Frame:
    """One tree being expanded: its file, bound parameters and blackboard namespace."""

    tree: TreeFile
    bindings: dict[str, Any]
    namespace: str
    stack: tuple[Path, ...]
    used_namespaces: dict[str, int] = field(default_factory=dict)


@dataclass
class CompiledTree:
    """A tree ready to run: the py_trees root and what it was compiled from."""

    root: py_trees.behaviour.Behaviour
    name: str
    file: str
    bindings: dict[str, Any]
    params: dict[str, TreeParam] = field(default_factory=dict)  # what the tree file declares
    warnings: list[Diagnostic] = field(default_factory=list)  # valid, but likely not meant

    def behaviours(self) -> list[py_trees.behaviour.Behaviour]:
        return list(self.root.iterate())


class Compiler:
    """Compiles tree files with one registry and one library, collecting problems."""

    def __init__(self, registry: Registry, library: TreeLibrary, placeholders: bool = False):
        self.registry = registry
        self.library = library
        self.placeholders = placeholders  # unbound required parameters of the top tree become $name
        self.diagnostics = Diagnostics()
        self.depth = 0  # nodes from the root to the one being compiled, subtrees' included
        self.too_deep = False

    # -- trees --------------------------------------------------------------------------

    def compile_file(self, path: Path, bindings: Mapping[str, Any], bindings_at: Location | None,
                     display: str | None = None) -> CompiledTree | None:
        tree = self.library.load(path, self.diagnostics, display)
        if tree is None:
            return None
        given = dict(bindings)
        if self.placeholders:
            for name, declared in tree.params.items():
                if declared.required and name not in given:
                    given[name] = Placeholder(name)
        bound = self._bind(tree, given, bindings_at or Location(tree.display, 1, 1), None)
        if bound is None:
            return None
        frame = _Frame(tree, bound, "/" + tree.name, (tree.path,))
        root = self._root(frame, tree.name)
        if root is None or self.diagnostics:
            return None
        check_blackboard(root, self.diagnostics)
        if self.diagnostics:
            return None
        return CompiledTree(root, tree.name, tree.display, bound, tree.params, list(self.library.warnings))

    def _bind(self, tree: TreeFile, given: dict[str, Any], at: Location, locations: YMap | None
              ) -> dict[str, Any] | None:
        ok = True
        bound: dict[str, Any] = {}
        for name, value in given.items():
            where = location_of(locations, name, of_key=True) if locations is not None else at
            if name not in tree.params:
                self.diagnostics.add(where, f"tree {tree.name!r} has no parameter {name!r}",
                                     expected=", ".join(tree.params) or "no parameters",
                                     suggestion=did_you_mean(name, tree.params))
                ok = False
                continue
            declared = tree.params[name]
            problem = check_value(Param(name, declared.type), value)
            if problem:
                self.diagnostics.add(where, f"parameter {name!r} of tree {tree.name!r}: {problem}",
                                     expected=_TYPE_WORDS[declared.type], found=_describe(value))
                ok = False
            bound[name] = value
        for name, declared in tree.params.items():
            if name not in bound:
                if declared.required:
                    self.diagnostics.add(at, f"tree {tree.name!r} needs parameter {name!r}",
                                         expected=declared.doc or _TYPE_WORDS[declared.type])
                    ok = False
                else:
                    bound[name] = declared.default
        return {name: bound[name] for name in tree.params if name in bound} if ok else None

    def _root(self, frame: _Frame, label: str) -> py_trees.behaviour.Behaviour | None:
        data = frame.tree.data
        behaviour = self._node(data["root"], data, "root", frame, label, "root")
        if behaviour is not None:
            info = behaviour.cutpour
            behaviour.cutpour = NodeInfo(info.type, info.label, info.path, info.params, info.location,
                                         subtree=frame.tree.name, origin=info.origin)
        return behaviour

    # -- nodes --------------------------------------------------------------------------

    def _node(self, raw: Any, parent: Any, key: Any, frame: _Frame, path: str, yaml_path: str
              ) -> py_trees.behaviour.Behaviour | None:
        self.depth += 1
        try:
            if self.depth > MAX_TREE_DEPTH:
                if not self.too_deep:
                    self.too_deep = True
                    self.diagnostics.add(location_of(parent, key) or Location(frame.tree.display),
                                         f"the tree nests deeper than {MAX_TREE_DEPTH} nodes (its subtrees' "
                                         "included)", path=yaml_path,
                                         expected=f"at most {MAX_TREE_DEPTH} nodes from the root to a leaf")
                return None
            return self._node_at(raw, parent, key, frame, path, yaml_path)
        finally:
            self.depth -= 1

    def _node_at(self, raw: Any, parent: Any, key: Any, frame: _Frame, path: str, yaml_path: str
                 ) -> py_trees.behaviour.Behaviour | None:
        where = location_of(parent, key) or Location(frame.tree.display)
        if not isinstance(raw, YMap) or len(raw) != 1:
            self.diagnostics.add(where, "a node is a mapping with one key, its type", path=yaml_path,
                                 expected="e.g. {sequence: {children: [...]}}", found=_describe_node(raw))
            return None
        (type_name, args), = raw.items()
        type_at = location_of(raw, type_name, of_key=True)
        if type_name == "subtree":
            return self._subtree(args, raw, frame, path, f"{yaml_path}/subtree", type_at)
        node_type = self.registry.get(type_name) if isinstance(type_name, str) else None
        if node_type is None:
            failed = "".join(f"; {why}" for why in self.registry.plugin_failures)
            self.diagnostics.add(type_at, f"unknown node type {type_name!r}{failed}", path=yaml_path,
                                 expected="a registered node type (bt-run nodes lists them)",
                                 suggestion=self.registry.suggest(type_name) if isinstance(type_name, str) else None)
            return None
        yaml_path = f"{yaml_path}/{node_type.name}"
        if args is None:
            args = YMap()
            args.location, args.key_locations, args.value_locations = type_at, {}, {}
        if not isinstance(args, YMap):
            self.diagnostics.add(location_of(raw, type_name), f"the parameters of {node_type.name} must be a mapping",
                                 path=yaml_path, found=_describe(args))
            return None
        values, label = self._params(node_type, args, frame, yaml_path)
        children = self._children(node_type, args, frame, path, yaml_path)
        if values is None or children is None:
            return None
        values = params_of(values, node_type)  # defaults made explicit: built and shown
        own_path = path
        context = BuildContext(self.registry, frame.namespace)
        try:
            behaviour = node_type.build(own_path, values, children, context)
        except (ValueError, TypeError, KeyError) as error:
            self.diagnostics.add(type_at, f"cannot build {node_type.name}: {error}", path=yaml_path)
            return None
        except Exception as error:  # noqa: BLE001 - a plug-in's constructor with a bug: said where, and whose
            if node_type.origin == "cutpour":
                raise
            self.diagnostics.add(type_at, f"cannot build {node_type.name}: {node_type.origin} raised "
                                          f"{type(error).__name__}: {error} (a bug in that plug-in)", path=yaml_path)
            return None
        shown = tuple((k, v) for k, v in values.items())
        behaviour.cutpour = NodeInfo(node_type.name, label, own_path, shown, type_at, origin=node_type.origin)
        return behaviour

    def _params(self, node_type: NodeType, args: YMap, frame: _Frame, yaml_path: str
                ) -> tuple[dict[str, Any] | None, str]:
        ok = True
        values: dict[str, Any] = {}
        label = node_type.name
        for key, raw in args.items():
            if key in node_type.child_keys:
                continue
            where = location_of(args, key)
            if key == "name":
                if isinstance(raw, str) and re.match(r"^[A-Za-z0-9_.\-]+$", raw):
                    label = raw
                else:
                    self.diagnostics.add(where, "a node name is a word", path=yaml_path,
                                         expected="letters, digits, _ . -", found=_describe(raw))
                    ok = False
                continue
            param = node_type.param(key) if isinstance(key, str) else None
            if param is None:
                self.diagnostics.add(location_of(args, key, of_key=True), f"{node_type.name} has no parameter {key!r}",
                                     path=yaml_path, expected=", ".join(node_type.keys),
                                     suggestion=did_you_mean(key, node_type.keys))
                ok = False
                continue
            value = self._substitute(raw, where, frame, yaml_path)
            if value is _INVALID:
                ok = False
                continue
            problem = check_value(param, value)
            if problem:
                self.diagnostics.add(where, f"{node_type.name}.{key}: {problem}", path=yaml_path,
                                     expected=param.describe(), found=_describe(value))
                ok = False
                continue
            values[key] = value
        for param in node_type.params:
            if param.required and param.name not in values and param.name not in args:
                self.diagnostics.add(args.location, f"{node_type.name} needs parameter {param.name!r}",
                                     path=yaml_path, expected=param.describe())
                ok = False
        return (values if ok else None), label

    def _substitute(self, raw: Any, where: Location, frame: _Frame, yaml_path: str) -> Any:
        """``$param`` to its bound value, ``"{key}"`` to a blackboard read, inside lists too."""
        if isinstance(raw, str):
            match = _PARAM_REF.match(raw)
            if match:
                name = match.group(1)
                if name not in frame.bindings:
                    self.diagnostics.add(where, f"tree {frame.tree.name!r} has no parameter {name!r}", path=yaml_path,
                                         expected=", ".join("$" + p for p in frame.tree.params) or "no parameters",
                                         suggestion=("$" + s) if (s := did_you_mean(name, frame.tree.params)) else None)
                    return _INVALID
                return frame.bindings[name]
            match = _BLACKBOARD_REF.match(raw)
            if match:
                return BlackboardRef(match.group(1), frame.namespace)
            if _BRACED.match(raw):
                self.diagnostics.add(where, f"{raw!r} is not a blackboard read: {raw[1:-1]!r} is not a key",
                                     path=yaml_path, expected="\"{key}\" with a key of letters, digits and _ "
                                     "(a subtree reads its caller's keys through `with`)")
                return _INVALID
            if raw.startswith("$$"):
                return raw[1:]
            return raw
        if isinstance(raw, list):
            items = [self._substitute(v, location_of(raw, i) or where, frame, yaml_path) for i, v in enumerate(raw)]
            return _INVALID if any(v is _INVALID for v in items) else items
        if isinstance(raw, dict):
            items = {k: self._substitute(v, location_of(raw, k) or where, frame, yaml_path) for k, v in raw.items()}
            return _INVALID if any(v is _INVALID for v in items.values()) else items
        return raw

    def _children(self, node_type: NodeType, args: YMap, frame: _Frame, path: str, yaml_path: str
                  ) -> list | None:
        children: list = []
        ok = True
        labels: dict[str, int] = {}

        def child_path(raw: Any) -> str:
            label = _label_of(raw, self.registry)
            labels[label] = labels.get(label, 0) + 1
            suffix = f"#{labels[label]}" if labels[label] > 1 else ""
            return f"{path}/{label}{suffix}"

        for key in node_type.child_keys:
            if key not in args:
                self.diagnostics.add(args.location, f"{node_type.name} needs {key!r}", path=yaml_path,
                                     expected="a list of nodes" if key == "children" else "a node")
                ok = False
                continue
            raw = args[key]
            if key == "children":
                if not isinstance(raw, YSeq) or not raw:
                    self.diagnostics.add(location_of(args, key), f"{node_type.name}.children must be a list of nodes",
                                         path=yaml_path, expected="at least one node", found=_describe(raw))
                    ok = False
                    continue
                for i, item in enumerate(raw):
                    child = self._node(item, raw, i, frame, child_path(item), f"{yaml_path}/children[{i}]")
                    ok = ok and child is not None
                    children.append(child)
            else:
                child = self._node(raw, args, key, frame, child_path(raw), f"{yaml_path}/{key}")
                ok = ok and child is not None
                children.append(child)
        return children if ok else None

    def _subtree(self, args: Any, raw: YMap, frame: _Frame, path: str, yaml_path: str, type_at: Location
                 ) -> py_trees.behaviour.Behaviour | None:
        if not isinstance(args, YMap):
            self.diagnostics.add(type_at, "subtree needs a mapping", path=yaml_path,
                                 expected="{tree: NAME, with: {...}}", found=_describe(args))
            return None
        ok = True
        for key in args:
            if key not in ("tree", "with", "name"):
                self.diagnostics.add(location_of(args, key, of_key=True), f"subtree has no parameter {key!r}",
                                     path=yaml_path, expected="tree, with, name",
                                     suggestion=did_you_mean(key, ("tree", "with", "name")))
                ok = False
        reference = args.get("tree")
        if not isinstance(reference, str) or not reference:
            self.diagnostics.add(location_of(args, "tree") if "tree" in args else type_at, "subtree needs a tree",
                                 path=yaml_path, expected="a tree name or a path to a .yaml file",
                                 found=_describe(reference))
            return None
        given = args.get("with")
        if given is None:
            given = YMap()
            given.location, given.key_locations, given.value_locations = type_at, {}, {}
        if not isinstance(given, YMap):
            self.diagnostics.add(location_of(args, "with"), "subtree.with must map parameters to values",
                                 path=yaml_path, found=_describe(given))
            return None
        target = self.library.resolve(reference, frame.tree.path)
        if target is None:
            nearby = {p.name: p for p in frame.tree.path.parent.glob("*.yaml")}
            names = {**self.library.names(), **{Path(n).stem: p for n, p in nearby.items()}}
            is_path = reference.endswith((".yaml", ".yml")) or "/" in reference
            self.diagnostics.add(location_of(args, "tree"), f"no tree {reference!r}", path=yaml_path,
                                 expected=("a file next to " + frame.tree.display) if is_path
                                 else ("one of " + ", ".join(names)) if names else "a tree file",
                                 suggestion=did_you_mean(Path(reference).name, nearby) if is_path
                                 else did_you_mean(reference, names))
            return None
        if target.resolve() in frame.stack:
            chain = " -> ".join(p.stem for p in (*frame.stack, target))
            self.diagnostics.add(location_of(args, "tree"), f"subtree cycle: {chain}", path=yaml_path)
            return None
        tree = self.library.load(target, self.diagnostics)
        if tree is None:
            return None
        values = {}
        for name, value in given.items():
            value = self._substitute(value, location_of(given, name), frame, yaml_path)
            if value is _INVALID:
                ok = False
            values[name] = value
        if not ok:
            return None
        bound = self._bind(tree, values, location_of(args, "tree"), given)
        if bound is None:
            return None
        label = args.get("name") if isinstance(args.get("name"), str) else tree.name
        count = frame.used_namespaces.get(label, 0) + 1
        frame.used_namespaces[label] = count
        namespace = f"{frame.namespace}/{label}" + (f"_{count}" if count > 1 else "")
        inner = _Frame(tree, bound, namespace, (*frame.stack, tree.path))
        return self._root(inner, path)


class _Invalid:
    pass


_INVALID: Any = _Invalid()


def _describe_node(raw: Any) -> str:
    if isinstance(raw, dict):
        return f"a mapping with {len(raw)} keys ({', '.join(map(str, raw))})" if raw else "an empty mapping"
    return _describe(raw)


def _label_of(raw: Any, registry: Registry) -> str:
    """The path label of a child: its name, its subtree's tree name, or its node type."""
    if isinstance(raw, dict) and len(raw) == 1:
        (type_name, args), = raw.items()
        if isinstance(args, dict) and isinstance(args.get("name"), str):
            return args["name"]
        if type_name == "subtree" and isinstance(args, dict) and isinstance(args.get("tree"), str):
            return Path(args["tree"]).stem
        node_type = registry.get(type_name) if isinstance(type_name, str) else None
        return node_type.name if node_type else str(type_name)
    return "node"


def compile_tree(
    source: str | Path,
    bindings: Mapping[str, Any] | None = None,
    *,
    registry: Registry | None = None,
    library: TreeLibrary | None = None,
    bindings_at: Location | None = None,
    placeholders: bool = False,
) -> CompiledTree:
    """Compile a tree file (a path, or a tree name found in the library) with bound parameters.

    ``placeholders=True`` lets required parameters stay unbound (shown as ``$name``): for
    validating and rendering a tree on its own, never for running it. Raises
    :class:`InputErrors` with every problem found.
    """
    from cutpour.language.nodes_registry import default_registry

    registry = registry or default_registry()
    library = library or TreeLibrary()
    compiler = Compiler(registry, library, placeholders)
    path = Path(source)
    if not path.is_file():
        named = library.names().get(str(source))
        if named is None:
            suggestion = did_you_mean(str(source), library.names())
            known = ", ".join(library.names())
            raise InputErrors([
                Diagnostic(Location(str(source)), f"no tree file or tree named {str(source)!r}",
                      expected="a path to a .yaml file" + (f" or one of {known}" if known else ""),
                      suggestion=suggestion)
            ])
        path = named
    tree = compiler.compile_file(path, bindings or {}, bindings_at)
    compiler.diagnostics.raise_if_any()
    assert tree is not None  # no diagnostics means a tree
    return tree


