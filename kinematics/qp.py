"""The QP backends one IK step can use, all for ``min 1/2 x'Hx + c'x s.t. lower <= x <= upper``.

Names are qpsolvers' solver names (``osqp``, ``daqp``, ``proxqp``, ...), solved through
``qpsolvers.solve_qp``. ``daqp-box`` calls DAQP's simple-bound interface directly: the same
solver as ``daqp``, without qpsolvers' conversion of bounds into general constraints,
which costs more than the solve itself for a 7 to 15 variable problem.
``benchmarks/ik.py`` measures them; :data:`DEFAULT_SOLVER` is the fastest that keeps every
joint within its limits.
"""

from __future__ import annotations

import daqp
import numpy as np

from .exceptions import QPSolverError, UnknownNameError

__all__ = ["DEFAULT_SOLVER", "available_solvers", "solve_box_qp", "solve_constrained_qp"]

#: Chosen from benchmarks/ik.py (see docs/kinematics.md).
DEFAULT_SOLVER = "daqp-box"

_SPARSE_SOLVERS = {"osqp", "scs", "clarabel", "piqp", "highs"}
_WORKSPACES: dict[int, "daqp.Model"] = {}


def available_solvers() -> list[str]:
    """Backends installed here: qpsolvers' list, plus ``daqp-box`` when DAQP is there."""
    import qpsolvers  # a quarter of a second (scipy's sparse and linalg): only when a name is asked for

    names = sorted(qpsolvers.available_solvers)
    return (["daqp-box"] if "daqp" in names else []) + names


def _osqp_version_kwargs() -> dict:
    import osqp

    major = int(str(getattr(osqp, "__version__", "0")).split(".")[0] or 0)
    return {"polishing": True, "raise_error": False} if major >= 1 else {"polish": True}


def _daqp_box(hessian: np.ndarray, linear: np.ndarray, lower: np.ndarray, upper: np.ndarray) -> np.ndarray:
    # One DAQP workspace per problem size, set up once and updated in place: consecutive IK
    # steps also warm-start from the previous active set.
    n = linear.shape[0]
    workspace = _WORKSPACES.get(n)
    if workspace is None:
        workspace = _WORKSPACES[n] = daqp.Model()
        exitflag = workspace.setup(hessian, linear, np.zeros((0, n)), upper, lower)[0]
    else:
        exitflag = workspace.update(H=hessian, f=linear, bupper=upper, blower=lower)
    if exitflag < 0:
        raise QPSolverError("daqp-box", f"setup exit flag {exitflag}")
    x, _, exitflag, _ = workspace.solve()
    if exitflag < 1:
        _WORKSPACES.pop(n, None)  # start the next problem from a clean workspace
        raise QPSolverError("daqp-box", f"exit flag {exitflag}")
    return x


def solve_box_qp(
    hessian: np.ndarray,
    linear: np.ndarray,
    lower: np.ndarray,
    upper: np.ndarray,
    solver: str = DEFAULT_SOLVER,
) -> np.ndarray:
    """The minimiser of the box-constrained QP, or :class:`QPSolverError`."""
    if solver == "daqp-box":
        return _daqp_box(hessian, linear, lower, upper)
    import qpsolvers

    if solver not in qpsolvers.available_solvers:
        raise UnknownNameError("QP solver", solver, available_solvers())
    kwargs: dict = {}
    if solver in _SPARSE_SOLVERS:
        import scipy.sparse

        hessian = scipy.sparse.csc_matrix(hessian)
    if solver == "osqp":  # its defaults stop at 1e-3: too loose for joint limits to 1e-6
        kwargs = {"eps_abs": 1e-9, "eps_rel": 1e-9, "max_iter": 50000, **_osqp_version_kwargs()}
    x = qpsolvers.solve_qp(hessian, linear, lb=lower, ub=upper, solver=solver, **kwargs)
    if x is None:
        raise QPSolverError(solver)
    return np.asarray(x)


def solve_constrained_qp(
    hessian: np.ndarray,
    linear: np.ndarray,
    lower: np.ndarray,
    upper: np.ndarray,
    rows: np.ndarray,
    bounds: np.ndarray,
) -> np.ndarray:
    """The minimiser of the box QP with the extra inequalities ``rows x <= bounds`` (the
    distance constraints of a collision-avoiding step), by DAQP; or :class:`QPSolverError`."""
    n = linear.shape[0]
    upper_all = np.concatenate([upper, bounds])
    lower_all = np.concatenate([lower, np.full(bounds.shape[0], -1e30)])
    x, _, exitflag, _ = daqp.solve(hessian, linear, np.ascontiguousarray(rows, dtype=float), upper_all, lower_all,
                                   np.zeros(n + bounds.shape[0], dtype=np.int32))
    if exitflag < 1:
        raise QPSolverError("daqp", f"exit flag {exitflag} with {bounds.shape[0]} distance constraints")
    return np.asarray(x)
