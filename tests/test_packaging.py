"""cutpour as a user installs it: a wheel built from the sdist, installed without ``-e`` into a
fresh virtual environment, runs a built-in scenario and validates it from a folder outside
the checkout (an editable install hides a package or data file left out of the wheel)."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tarfile
import venv
import zipfile
from collections.abc import Iterator
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PACKAGE_DIRS = {"cutpour": ROOT / "cutpour", "cutpour/nodes": ROOT / "nodes", "cutpour/planning": ROOT / "planning",
                "cutpour/kinematics": ROOT / "kinematics",
                "cutpour/trees": ROOT / "trees", "cutpour/objects": ROOT / "objects",
                "cutpour/scenarios": ROOT / "scenarios", "cutpour/sweeps": ROOT / "sweeps"}

pytestmark = pytest.mark.xdist_group("wheel")


def _clean_env() -> dict[str, str]:
    """The environment without anything that points into the checkout."""
    env = {k: v for k, v in os.environ.items() if not k.startswith(("PYTHON", "VIRTUAL_ENV"))}
    env["PATH"] = os.pathsep.join(p for p in env.get("PATH", "").split(os.pathsep) if ".venv" not in p)
    return env


@pytest.fixture(scope="module")
def dist(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """An sdist, and the wheel built from it (``python -m build``)."""
    out = tmp_path_factory.mktemp("dist")
    built = subprocess.run([sys.executable, "-m", "build", "--outdir", str(out), str(ROOT)], capture_output=True,
                           text=True, env=_clean_env())
    assert built.returncode == 0, built.stdout[-2000:] + built.stderr[-2000:]
    return out


@pytest.fixture(scope="module")
def installed(dist: Path, tmp_path_factory: pytest.TempPathFactory) -> Iterator[Path]:
    """A fresh virtual environment with the wheel (and its dependencies) installed; removed
    afterwards (it takes about 1.6 GB)."""
    env_dir = tmp_path_factory.mktemp("venv") / "env"
    venv.EnvBuilder(with_pip=True).create(env_dir)
    wheel = next(dist.glob("cutpour-*.whl"))
    pip = subprocess.run([str(env_dir / "bin" / "python"), "-m", "pip", "install", "--quiet", str(wheel)],
                         capture_output=True, text=True, env=_clean_env())
    assert pip.returncode == 0, pip.stderr[-3000:]
    yield env_dir
    shutil.rmtree(env_dir, ignore_errors=True)


def _expected_files() -> set[str]:
    """Every module and YAML file of the package, as the wheel should hold it."""
    files = set()
    for prefix, folder in PACKAGE_DIRS.items():
        for path in folder.rglob("*"):
            if path.suffix in (".py", ".yaml", ".typed", ".js", ".css") and "__pycache__" not in path.parts:
                files.add(f"{prefix}/{path.relative_to(folder)}")
    return files


def test_the_wheel_and_the_sdist_hold_every_module_and_data_file(dist: Path) -> None:
    wheel = next(dist.glob("cutpour-*.whl"))
    names = set(zipfile.ZipFile(wheel).namelist())
    missing = sorted(_expected_files() - names)
    assert not missing, missing
    assert any(n.endswith(".dist-info/licenses/LICENSE") for n in names)
    assert not any(n.startswith(("nodes/", "planning/", "kinematics/", "tests/")) for n in names)  # nothing bare at the top
    sdist = next(dist.glob("cutpour-*.tar.gz"))
    members = {m.split("/", 1)[1] for m in tarfile.open(sdist).getnames() if "/" in m}
    assert "LICENSE" in members and "scenarios/faults/cut_slip.yaml" in members and "cutpour/world/scene.py" in members


def test_a_plain_install_runs_and_validates_a_builtin_scenario(installed: Path, tmp_path: Path) -> None:
    python, bt_run = installed / "bin" / "python", installed / "bin" / "bt-run"
    where = subprocess.run([str(python), "-c", "import cutpour; print(cutpour.__file__)"], capture_output=True,
                           text=True, cwd=tmp_path, env=_clean_env())
    imported = Path(where.stdout.strip()).resolve()
    assert installed.resolve() in imported.parents and ROOT not in imported.parents, imported
    checked = subprocess.run([str(bt_run), "validate", "bread_island"], capture_output=True, text=True, cwd=tmp_path,
                             env=_clean_env())
    assert checked.returncode == 0, checked.stdout + checked.stderr
    assert "valid scenario" in checked.stdout
    ran = subprocess.run([str(bt_run), "bread_island"], capture_output=True, text=True, cwd=tmp_path, env=_clean_env())
    assert ran.returncode == 0, ran.stdout + ran.stderr
    assert "expect: passed" in ran.stdout and (tmp_path / "runs" / "bread_island" / "report.json").is_file()
    page = (tmp_path / "runs" / "bread_island" / "view.html").read_text()  # its scripts, from the wheel
    assert "Chart.js v4" in page and "function timelineCard" in page
