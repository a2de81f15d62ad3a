"""The arithmetic a run decides by rounds the same on every machine (docs/determinism.md).

Two halves: kinematics/reproducible.py's functions agree with numpy's to the last few bits and
give the same bits whatever BLAS kernel or SIMD path numpy picks (checked in subprocesses), and
no module of cutpour's run-time code calls what does not (``@``, ``np.dot``, ``np.linalg``,
numpy's dispatched transcendental functions), so that a new call cannot slip in.
"""

from __future__ import annotations

import ast
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from cutpour.kinematics.reproducible import arccos, arctan2, dot, exp, log, matmul, norm, solve

ROOT = Path(__file__).resolve().parents[1]
RUN_TIME_CODE = ("cutpour", "nodes", "planning", "kinematics")
#: numpy functions whose float64 loops are chosen for the processor at load time (SIMD
#: dispatch), measured to change bits under NPY_DISABLE_CPU_FEATURES; np.sin, np.cos, np.sqrt
#: and np.hypot go to the C library or are exact, and stay allowed.
DISPATCHED = {"arccos", "arcsin", "arctan", "arctan2", "arccosh", "arcsinh", "arctanh", "exp", "exp2", "expm1",
              "log", "log2", "log10", "log1p", "power", "float_power", "tan", "tanh", "sinh", "cosh", "cbrt"}
#: what numpy hands to BLAS or LAPACK
BLAS = {"dot", "matmul", "inner", "vdot", "tensordot", "kron"}


def _calls_that_round_by_machine(path: Path) -> list[str]:
    found = []
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        where = f"{path.relative_to(ROOT)}:{getattr(node, 'lineno', '?')}"
        if isinstance(node, (ast.BinOp, ast.AugAssign)) and isinstance(node.op, ast.MatMult):
            found.append(f"{where}: the @ operator (use reproducible.matmul)")
        elif isinstance(node, ast.Call) and isinstance(node.func, ast.Attribute):
            owner, name = ast.unparse(node.func.value), node.func.attr
            if owner in ("np", "numpy") and name in DISPATCHED | BLAS:
                found.append(f"{where}: np.{name}")
            elif owner in ("np.linalg", "numpy.linalg"):
                if name == "norm" and any(k.arg == "axis" for k in node.keywords):
                    continue  # along an axis: a sum of squares in numpy's own loops, no BLAS
                found.append(f"{where}: np.linalg.{name}")
            elif name == "dot" and owner not in ("math",):
                found.append(f"{where}: .dot()")
            elif name == "einsum" and any(k.arg == "optimize" for k in node.keywords):
                found.append(f"{where}: np.einsum(optimize=...) may hand the product to BLAS")
    return found


def test_no_run_time_module_calls_what_rounds_by_the_machine() -> None:
    modules = [p for folder in RUN_TIME_CODE for p in sorted((ROOT / folder).rglob("*.py"))
               if p.name != "reproducible.py"]
    assert len(modules) > 50
    found = [line for path in modules for line in _calls_that_round_by_machine(path)]
    assert found == []


def test_the_guard_finds_each_kind_of_call(tmp_path: Path) -> None:
    sample = ROOT / "tests" / "_sample_numerics.py"
    sample.write_text("import numpy as np\nx = a @ b\ny = np.linalg.norm(v)\nz = np.arccos(c)\nw = u.dot(v)\n"
                      "k = np.linalg.norm(m, axis=1)\nq = np.sin(c)\n")
    try:
        found = _calls_that_round_by_machine(sample)
    finally:
        sample.unlink()
    assert [f.split(": ", 1)[1].split(" ")[0] for f in found] == ["the", "np.linalg.norm", "np.arccos", ".dot()"]


def test_the_functions_agree_with_numpy() -> None:
    rng = np.random.default_rng(3)
    a, b, v = rng.normal(size=(4, 3)), rng.normal(size=(3, 5)), rng.normal(size=3)
    stack = rng.normal(size=(6, 3, 3))
    assert np.allclose(matmul(a, b), a @ b, rtol=1e-14, atol=1e-14)
    assert np.allclose(matmul(a, v), a @ v) and np.allclose(matmul(v, b), v @ b)
    assert np.allclose(matmul(stack, stack), stack @ stack)
    assert matmul(v, v) == pytest.approx(v @ v, rel=1e-15) and dot(v, v) == pytest.approx(v @ v, rel=1e-15)
    assert norm(v) == pytest.approx(float(np.linalg.norm(v)), rel=1e-15)
    assert norm(a) == pytest.approx(float(np.linalg.norm(a)), rel=1e-15)  # every entry, as numpy's Frobenius
    square = rng.normal(size=(5, 5)) + 5 * np.eye(5)
    rhs = rng.normal(size=(5, 2))
    assert np.allclose(solve(square, rhs), np.linalg.solve(square, rhs), rtol=1e-12, atol=1e-12)
    assert np.allclose(solve(square, rhs[:, 0]), np.linalg.solve(square, rhs[:, 0]), rtol=1e-12, atol=1e-12)
    x = np.clip(rng.normal(size=(3, 4)), -1, 1)
    assert arccos(x).shape == (3, 4) and np.allclose(arccos(x), np.arccos(x), rtol=1e-15, atol=0)
    assert np.allclose(arctan2(x, x + 2), np.arctan2(x, x + 2), rtol=1e-15, atol=0)
    assert np.allclose(exp(x), np.exp(x), rtol=1e-15) and np.allclose(log(x + 2), np.log(x + 2), rtol=1e-15)
    assert isinstance(arccos(0.5), float)


def test_the_functions_refuse_shapes_that_do_not_fit() -> None:
    with pytest.raises(ValueError, match="inner sizes"):
        matmul(np.zeros((2, 3)), np.zeros((2, 3)))
    with pytest.raises(ValueError, match="two vectors"):
        dot(np.zeros(3), np.zeros(4))
    with pytest.raises(np.linalg.LinAlgError):
        solve(np.zeros((2, 2)), np.ones(2))


_BITS = """
import hashlib, json, sys
import numpy as np
sys.path.insert(0, {root!r})
from cutpour.kinematics.reproducible import arccos, arctan2, dot, exp, matmul, norm, solve
rng = np.random.default_rng(1)
m, v = rng.normal(size=(40, 6, 9)), rng.normal(size=(40, 9))
x = np.clip(rng.normal(size=2000), -1, 1)
ours = [matmul(a.T, a) for a in m] + [matmul(a, w) for a, w in zip(m, v)] + [[dot(w, w), norm(w)] for w in v] \\
    + [solve(matmul(a.T, a) + np.eye(9), w) for a, w in zip(m, v)] + [arccos(x), arctan2(x, 1 + x * x), exp(x)]
numpys = [a.T @ a for a in m] + [[w @ w, np.linalg.norm(w)] for w in v] + [np.arccos(x), np.exp(x)]
bits = lambda arrays: hashlib.sha1(b"".join(np.ascontiguousarray(a, dtype=float).tobytes() for a in arrays)).hexdigest()
print(json.dumps({{"ours": bits(ours), "numpy": bits(numpys)}}))
"""


def _bits_under(env: dict[str, str]) -> dict[str, str]:
    clean = {k: v for k, v in os.environ.items() if k not in ("OPENBLAS_CORETYPE", "NPY_DISABLE_CPU_FEATURES")}
    done = subprocess.run([sys.executable, "-c", _BITS.format(root=str(ROOT))], env={**clean, **env},
                          capture_output=True, text=True, check=True, timeout=120)
    return json.loads(done.stdout)


def test_the_same_bits_under_every_blas_kernel_and_simd_path() -> None:
    """The reproducible functions give the same bits under every setting; numpy's own products
    and functions do not (on this kind of machine: the message shows both)."""
    settings = [{}, {"OPENBLAS_CORETYPE": "Haswell"}, {"OPENBLAS_CORETYPE": "Sandybridge"},
                {"NPY_DISABLE_CPU_FEATURES": "X86_V4 AVX512_ICL"}, {"OPENBLAS_NUM_THREADS": "1"}]
    seen = [_bits_under(env) for env in settings]
    assert len({s["ours"] for s in seen}) == 1, seen


#: Distances to a box after a first query in a fresh process: along an axis (the box's support
#: asked about a direction with zero components) or not; with or without cutpour's pin first.
_FIRST_QUERY_PROBE = """
import sys
import numpy as np
import coal
if sys.argv[1] == "pinned":
    from cutpour.kinematics.collision import pinned_coal
    pinned_coal()
box = coal.Box(0.9, 2.2, 0.9)
turned = np.array([[0.36, 0.48, -0.8], [-0.8, 0.6, 0.0], [0.48, 0.64, 0.6]])
first = np.eye(3) if sys.argv[2] == "along-an-axis" else turned
coal.distance(coal.Cylinder(0.03, 0.1), coal.Transform3s(first, np.zeros(3)), box,
              coal.Transform3s(np.eye(3), np.array([0.8, 0.0, 0.3])), coal.DistanceRequest(), coal.DistanceResult())
print(coal.__version__, np.array([coal.distance(coal.Cylinder(0.03, 0.1), coal.Transform3s(turned, np.array([0.1, 0.05 * k, 0.6])),
      box, coal.Transform3s(np.eye(3), np.array([0.8, 0.0, 0.3])), coal.DistanceRequest(), coal.DistanceResult())
      for k in range(30)]).tobytes().hex())
"""


def test_a_distance_to_a_box_does_not_depend_on_the_first_query_of_the_process() -> None:
    """coal 3.0's box support keeps what its first query in a process was (pinned_coal's
    docstring): once cutpour's scene has pinned it, distances to boxes are the same bits
    whatever a process asked first; unpinned, they differ by about 1e-10 m."""
    def probe(pinned: str, first: str) -> tuple[str, str]:
        done = subprocess.run([sys.executable, "-c", _FIRST_QUERY_PROBE, pinned, first], capture_output=True, text=True,
                              timeout=120, check=True)
        version, bits = done.stdout.split()
        return version, bits

    version, along = probe("pinned", "along-an-axis")
    assert probe("pinned", "turned")[1] == along
    if version.startswith("3.0."):  # the coal this was found in: the probe sees the difference
        assert probe("unpinned", "turned")[1] != probe("unpinned", "along-an-axis")[1]
