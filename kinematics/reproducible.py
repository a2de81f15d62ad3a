"""Arithmetic that rounds the same on every x86-64 machine, for everything a run decides.

numpy hands a matrix product (``a @ b``, ``np.dot``, ``np.linalg.norm`` of a vector, every
``np.linalg`` solve) to OpenBLAS, which picks its kernels for the processor at load time
(``OPENBLAS_CORETYPE`` overrides the pick): a Haswell kernel and a SkylakeX kernel add the
same products in another order, with or without fused multiply-adds, and the last bit of a
3-vector's dot product differs. numpy's own transcendental functions (``np.arccos``,
``np.exp``, ``np.log``, ``np.arctan2``, ``np.power``, ...) dispatch to SIMD code chosen for the
processor too (``NPY_DISABLE_CPU_FEATURES`` changes the pick). A last bit is enough: the
arm's next joint target moves by it, PyBullet's contacts resolve a little otherwise, and a
few hundred ticks later a pour stops at another tick.

The functions here avoid both: products go through ``np.einsum`` (numpy's own loops, compiled
for the baseline every x86-64 machine has, never BLAS), dot products through ``math.fsum``
(correctly rounded, so the order of the terms cannot matter), and the transcendental
functions through the C library's scalar ones (``math``), as ``np.sin``, ``np.cos`` and
``np.sqrt`` already do. A test forbids ``@`` and the dispatched numpy calls in cutpour's
run-time code, so a new one cannot slip in; docs/determinism.md says what the guarantee rests
on. They cost a microsecond or two more per call than BLAS on these small sizes.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

try:  # numpy 2
    from numpy._core.multiarray import c_einsum as _einsum
except ImportError:  # numpy 1.26
    from numpy.core.multiarray import c_einsum as _einsum

__all__ = ["arccos", "arcsin", "arctan2", "dot", "einsum", "exp", "log", "matmul", "norm", "solve"]

_PRODUCTS = {(1, 1): "i,i->", (2, 1): "ij,j->i", (1, 2): "j,jk->k", (2, 2): "ij,jk->ik"}


def matmul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``a @ b`` for vectors, matrices and stacks of matrices, never through BLAS."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    spec = _PRODUCTS.get((a.ndim, b.ndim))
    if spec is None:
        if a.ndim < 2 or b.ndim < 2:
            raise ValueError(f"matmul of shapes {a.shape} and {b.shape}: stacks need two matrix axes")
        spec = "...ij,...jk->...ik"
    if a.shape[-1] != b.shape[0 if b.ndim == 1 else -2]:
        raise ValueError(f"matmul of shapes {a.shape} and {b.shape}: the inner sizes differ")
    return _einsum(spec, a, b)  # np.einsum's own loop, without its Python wrapper (optimize=False)


def einsum(spec: str, *operands: np.ndarray) -> np.ndarray:
    """``np.einsum(spec, *operands)`` (no path optimisation: one loop, the same rounding),
    called without numpy's Python wrapper, a few microseconds a call in the IK's inner loop."""
    return _einsum(spec, *operands)


def dot(a: np.ndarray, b: np.ndarray) -> float:
    """The dot product of two vectors, correctly rounded from the rounded products."""
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    if a.shape != b.shape or a.ndim != 1:
        raise ValueError(f"dot of shapes {a.shape} and {b.shape}: two vectors of one length")
    return math.fsum((a * b).tolist())


def norm(v: np.ndarray) -> float:
    """The Euclidean length of a vector (of every entry, for an array of more axes)."""
    # squared as Python floats: the same correctly rounded products as numpy's, and a length
    # too great for a float is inf without numpy's overflow warning
    return math.sqrt(math.fsum([x * x for x in np.asarray(v, dtype=float).ravel().tolist()]))


def solve(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """``x`` with ``a x = b`` for a small square ``a`` (Gaussian elimination with partial
    pivoting, row by row in numpy's own loops): LAPACK's solve goes through BLAS."""
    m = np.array(a, dtype=float)
    x = np.array(b, dtype=float)
    n = m.shape[0]
    if m.shape != (n, n) or x.shape[0] != n:
        raise ValueError(f"solve of shapes {m.shape} and {x.shape}: a square matrix and as many rows")
    for col in range(n):
        pivot = col + int(np.argmax(np.abs(m[col:, col])))
        if m[pivot, col] == 0.0:
            raise np.linalg.LinAlgError("Singular matrix")
        if pivot != col:
            m[[col, pivot]] = m[[pivot, col]]
            x[[col, pivot]] = x[[pivot, col]]
        factors = m[col + 1:, col] / m[col, col]
        m[col + 1:] -= factors[:, None] * m[col]
        x[col + 1:] -= factors.reshape((-1,) + (1,) * (x.ndim - 1)) * x[col]
    for col in range(n - 1, -1, -1):
        x[col] = (x[col] - np.einsum("j,j...->...", m[col, col + 1:], x[col + 1:])) / m[col, col]
    return x


def _elementwise(function: Callable[..., float]) -> Callable[..., np.ndarray | float]:
    def apply(*args):
        arrays = np.broadcast_arrays(*(np.asarray(a, dtype=float) for a in args))
        if arrays[0].ndim == 0:
            return function(*(float(a) for a in arrays))
        values = [function(*items) for items in zip(*(a.ravel().tolist() for a in arrays))]
        return np.array(values, dtype=float).reshape(arrays[0].shape)

    apply.__name__ = function.__name__
    apply.__doc__ = f"numpy's ``{function.__name__}`` by the C library's scalar one, entry by entry."
    return apply


arccos = _elementwise(math.acos)
arcsin = _elementwise(math.asin)
arctan2 = _elementwise(math.atan2)
exp = _elementwise(math.exp)
log = _elementwise(math.log)
