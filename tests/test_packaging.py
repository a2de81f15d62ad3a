"""cutpour as a user installs it: a wheel built from the sdist, installed without ``-e`` into a
fresh virtual environment (its dependencies this one's), runs a built-in scenario and
validates it from a folder outside the checkout (an editable install hides a package or data
file left out of the wheel); the wheel's metadata asks for what pyproject.toml names."""

from __future__ import annotations

import os
import shutil
import subprocess
import sys
import tarfile
import sysconfig
import tomllib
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
    """A fresh virtual environment with the wheel installed from the wheel alone (``--no-deps``):
    its dependencies are this environment's, seen through a site directory added by a .pth
    file (installing them again would take 1.6 GB and most of this test's time; that the
    wheel asks for them is checked on its metadata). The checkout's own editable install is
    there too, behind the wheel's copy: the test asserts which one is imported."""
    env_dir = tmp_path_factory.mktemp("venv") / "env"
    venv.EnvBuilder(with_pip=False).create(env_dir)
    python = env_dir / "bin" / "python"
    site_dir = Path(subprocess.run([str(python), "-c", "import sysconfig; print(sysconfig.get_paths()['purelib'])"],
                                   capture_output=True, text=True, check=True).stdout.strip())
    deps = sysconfig.get_paths()["purelib"]
    (site_dir / "zz_dependencies.pth").write_text(f"import site; site.addsitedir({deps!r})\n")
    wheel = next(dist.glob("cutpour-*.whl"))
    pip = subprocess.run([sys.executable, "-m", "pip", "--python", str(python), "install", "--no-deps", "--quiet",
                          str(wheel)], capture_output=True, text=True, env=_clean_env())
    assert pip.returncode == 0, pip.stderr[-3000:]
    yield env_dir
    shutil.rmtree(env_dir, ignore_errors=True)


def test_the_wheel_asks_for_every_dependency_pyproject_names(dist: Path) -> None:
    """What a plain ``pip install`` of the wheel brings in is what pyproject.toml says."""
    wheel = next(dist.glob("cutpour-*.whl"))
    with zipfile.ZipFile(wheel) as archive:
        metadata = archive.read(next(n for n in archive.namelist() if n.endswith(".dist-info/METADATA"))).decode()
    from packaging.requirements import Requirement
    from packaging.utils import canonicalize_name

    def key(text: str) -> tuple[str, frozenset[str]]:
        requirement = Requirement(text)
        return canonicalize_name(requirement.name), frozenset(str(s) for s in requirement.specifier)

    asked = {key(line.split(":", 1)[1]) for line in metadata.splitlines()
             if line.startswith("Requires-Dist:") and "extra ==" not in line}
    declared = {key(d) for d in tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]["dependencies"]}
    assert asked == declared and declared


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
