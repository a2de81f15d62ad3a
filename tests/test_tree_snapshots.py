"""Every tree in trees/ (and the example trees in tests/trees/) renders to its golden file.

To accept a changed rendering on purpose: ``CUTPOUR_UPDATE_SNAPSHOTS=1 make test`` rewrites
tests/snapshots/, then review the diff with ``git diff tests/snapshots`` before committing.
"""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from cutpour.language.compiler import TreeLibrary, builtin_trees_dir, compile_tree
from cutpour.language.render import FORMATS, render

HERE = Path(__file__).parent
SNAPSHOTS = HERE / "snapshots"
TREES = sorted(builtin_trees_dir().glob("*.yaml")) + sorted((HERE / "trees").glob("*.yaml"))
UPDATE = os.environ.get("CUTPOUR_UPDATE_SNAPSHOTS") == "1"


def _rendering(path: Path, fmt: str) -> str:
    tree = compile_tree(path, library=TreeLibrary([path.parent]), placeholders=True)
    return render(tree, fmt)


@pytest.mark.parametrize("path", TREES, ids=[p.stem for p in TREES])
def test_tree_matches_its_snapshot(path: Path) -> None:
    golden = SNAPSHOTS / f"{path.stem}.txt"
    text = _rendering(path, "unicode")
    if UPDATE:
        golden.write_text(text)
    assert golden.is_file(), f"no snapshot for {path.name}: run CUTPOUR_UPDATE_SNAPSHOTS=1 make test"
    assert text == golden.read_text()


@pytest.mark.parametrize("fmt", FORMATS)
def test_renderings_are_deterministic(fmt: str) -> None:
    for path in TREES:
        assert _rendering(path, fmt) == _rendering(path, fmt)


def test_there_are_trees_to_snapshot() -> None:
    assert len(TREES) >= 2
