"""What may import what: the nodes and the planners reach the world only through the robot
interface (cutpour.robot_interface), so that none of them imports cutpour.world, the only code
that talks to PyBullet, not even for type checking; validation, the tree language and the
shared geometry need no simulator either."""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

#: Folders (or modules) and the packages their code may not import.
RULES = {
    "nodes": ("cutpour.world", "pybullet"),
    "planning": ("cutpour.world", "cutpour.nodes", "pybullet"),
    "kinematics": ("cutpour.world", "cutpour.nodes", "pybullet"),
    "cutpour/robot_interface.py": ("cutpour.world", "pybullet"),
    "cutpour/geometry.py": ("cutpour.world", "pybullet"),
    "cutpour/language": ("cutpour.world", "pybullet", "cutpour.running", "cutpour.faces"),
    "cutpour/files": ("cutpour.world", "pybullet", "cutpour.running", "cutpour.faces"),
}
#: The installed package name of each top-level folder, to read its relative imports.
PACKAGE = {"nodes": "cutpour.nodes", "planning": "cutpour.planning", "kinematics": "cutpour.kinematics", "cutpour": "cutpour"}


def _imports(path: Path, source: str | None = None) -> list[tuple[int, str]]:
    """(line, module) of every import in ``path`` (or in ``source``, as if it were there),
    relative ones made absolute."""
    parts = path.relative_to(ROOT).with_suffix("").parts
    package = [*PACKAGE[parts[0]].split("."), *parts[1:-1]]
    found = []
    for node in ast.walk(ast.parse(path.read_text() if source is None else source, str(path))):
        if isinstance(node, ast.Import):
            found += [(node.lineno, alias.name) for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = package[:len(package) - node.level + 1] if node.level else []
            module = ".".join([*base, *([node.module] if node.module else [])])
            found.append((node.lineno, module))
            found += [(node.lineno, f"{module}.{alias.name}") for alias in node.names]
    return found


def _files(where: str) -> list[Path]:
    target = ROOT / where
    return [target] if target.is_file() else sorted(target.rglob("*.py"))


@pytest.mark.parametrize("where", sorted(RULES))
def test_a_layer_imports_nothing_it_may_not(where: str) -> None:
    forbidden = RULES[where]
    found = [f"{path.relative_to(ROOT)}:{line}: imports {module}" for path in _files(where)
             for line, module in _imports(path) if module.startswith(forbidden)]
    assert found == []


def test_the_rule_sees_relative_and_lazy_imports() -> None:
    # read as if it were a module of nodes/, never written there (the other tests list nodes/)
    probe = ROOT / "nodes" / "_probe_layers.py"
    modules = [m for _, m in _imports(probe, "from ..world.scene import World\n\ndef f():\n    import pybullet\n")]
    assert "cutpour.world.scene" in modules and "pybullet" in modules
