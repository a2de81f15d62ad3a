#!/usr/bin/env python3
"""IK benchmark, TRAC-IK protocol: cutpour's IK against TRAC-IK, pink and PyBullet, same targets.

For each arm: N random joint configurations within the URDF limits (seeded), FK to the
wrist frame (``r_wrist_roll_link`` / ``l_wrist_roll_link``) with the torso locked, then a
full 6D IK from the nominal seed (mid-limits; 0 for continuous joints) with 5 ms of wall
time per query. A query succeeds when the wrist is within 1e-5 m and 1e-5 rad of the target
(the same test for every solver, computed with Pinocchio); ``within_limits_rate`` is the
fraction of answers inside the URDF limits to 1e-6. Measured, never asserted.

    python benchmarks/ik.py --targets 10000 --json benchmarks/results/ik.json
    python benchmarks/ik.py --targets 2000 --backends daqp-box,daqp,proxqp,osqp

TRAC-IK (the ``pytracik`` wheel: TRAC-IK's C++ with KDL and NLopt, its "Speed" solve type)
and pink need the ``bench`` extra (``pip install -e '.[bench]'``); without one, its column is
skipped and said so. TRAC-IK gets the same chain (from the torso's link, locked where cutpour's
model locks it, to the wrist), the same tolerance (its epsilon bounds each axis: TOL / sqrt(3)), the same 5 ms as its timeout.
"""

from __future__ import annotations

import argparse
import json
import math
import platform
import sys
import time
from pathlib import Path

import numpy as np
import pinocchio as pin

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from cutpour.kinematics import PR2_ARM_JOINTS, PR2_WRIST_FRAMES, FrameTask, RobotModel, pose_error, solve_pose  # noqa: E402

TOL = 1e-5
BUDGET_S = 5e-3
LIMIT_TOL = 1e-6


def errors(robot: RobotModel, positions: np.ndarray, frame: str, target: pin.SE3) -> tuple[float, float]:
    return pose_error(robot.frame_pose(positions, frame), target)


# -- the solvers: each returns joint positions (size nv) -----------------------------------


def run_cutpour(robot: RobotModel, frame: str, target: pin.SE3, seed: np.ndarray, k: int, backend: str):
    result = solve_pose(robot, [FrameTask(frame, target)], seed, rng=k, time_budget_s=BUDGET_S, solver=backend)
    return result.positions, result.iterations


class PinkSolver:
    """pink as it does best here: DAQP, its default configuration-limit gain 0.5, no velocity
    limit, damping 1e-9 (measured against gains 0.9 and 1, a velocity limit, damping up to
    1e-2, ProxQP), restarts after 25 iterations or 5 without a 10% error drop."""

    def __init__(
        self, robot: RobotModel, frame: str, backend: str = "daqp", *,
        config_limit_gain: float = 0.5, damping: float = 1e-9, velocity_limit: bool = False,
    ):
        import pink

        self.pink = pink
        self.robot = robot
        self.frame = frame
        self.fid = robot.frame_id(frame)
        self.backend = backend
        self.model = robot.model
        self.data = self.model.createData()
        self.task = pink.tasks.FrameTask(frame, position_cost=1.0, orientation_cost=1.0)
        self.limits = [pink.limits.ConfigurationLimit(self.model, config_limit_gain=config_limit_gain)]
        if velocity_limit:
            self.limits.append(pink.limits.VelocityLimit(self.model))
        self.damping = damping

    def __call__(self, target: pin.SE3, seed: np.ndarray, k: int):
        pink, robot = self.pink, self.robot
        self.task.set_target(target)
        started = time.perf_counter()
        rng = None
        q = robot.to_q(seed)
        conf = pink.Configuration(self.model, self.data, q, copy_data=False)
        history: list[float] = []
        best = (math.inf, q)
        iterations = 0
        while True:
            pose = self.data.oMf[self.fid]
            pos = float(np.linalg.norm(target.translation - pose.translation))
            rot = float(np.linalg.norm(pin.log3(pose.rotation.T @ target.rotation)))
            iterations += 1
            err = pos * pos + rot * rot
            if err < best[0]:
                best = (err, conf.q.copy())
            if (pos <= TOL and rot <= TOL) or time.perf_counter() - started > BUDGET_S:
                break
            history.append(err)
            if len(history) >= 25 or (len(history) > 5 and err > 0.81 * history[-6]):
                rng = rng or np.random.default_rng(k)
                conf.update(robot.to_q(robot.random_positions(rng)))
                history = []
                continue
            try:
                v = pink.solve_ik(
                    conf, [self.task], dt=1.0, solver=self.backend, damping=self.damping, limits=self.limits
                )
            except pink.exceptions.PinkError:
                rng = rng or np.random.default_rng(k)
                conf.update(robot.to_q(robot.random_positions(rng)))
                history = []
                continue
            conf.integrate_inplace(v, 1.0)
        return robot.to_positions(best[1], near=seed), iterations


class TracIkSolver:
    """TRAC-IK on the arm's chain from ``torso_lift_link`` to the wrist, the targets taken into
    that link's frame (fixed: the torso is locked), its answer put back in cutpour's order."""

    CHAIN_BASE = "torso_lift_link"

    def __init__(self, robot: RobotModel, side: str):
        from trac_ik import TracIK

        from cutpour.kinematics.robot import pr2_urdf_path

        self.robot = robot
        # its epsilon bounds each axis of the error twist; the test here bounds the norm of the
        # translation and of the rotation: per axis TOL / sqrt(3) is the same test
        self.solver = TracIK(self.CHAIN_BASE, PR2_WRIST_FRAMES[side], str(pr2_urdf_path()), timeout=BUDGET_S,
                             epsilon=TOL / math.sqrt(3), solver_type="Speed")
        if self.solver.dof != len(robot.joint_names):
            raise SystemExit(f"TRAC-IK's chain has {self.solver.dof} joints, cutpour's arm {len(robot.joint_names)}")
        # its URDF parser takes a joint's safety controller's soft limits where there is one
        # (0 to 0 for the PR2's in example-robot-data): the URDF's own limits, as cutpour's
        lower, upper = self.solver.joint_limits
        self.solver.joint_limits = (np.where(robot.continuous, lower, robot.lower).tolist(),
                                    np.where(robot.continuous, upper, robot.upper).tolist())
        self.to_chain = robot.frame_pose(robot.neutral(), self.CHAIN_BASE).inverse()

    def __call__(self, target: pin.SE3, seed: np.ndarray, k: int):
        local = self.to_chain * target
        found = self.solver.ik(local.translation, local.rotation, np.asarray(seed, dtype=float))
        return (seed.copy() if found is None else np.asarray(found, dtype=float)), 0


class PyBulletSolver:
    """PyBullet's calculateInverseKinematics (damped least squares), called again from its
    own answer until converged or out of time. ``null_space=True`` hands it the joint limits
    (its null-space variant); by default it runs as most users call it, without them."""

    def __init__(self, robot: RobotModel, side: str, null_space: bool = False):
        self.null_space = null_space
        import pybullet

        from cutpour.world import connect, load_pr2

        self.p = pybullet
        self.robot = robot
        self.frame = PR2_WRIST_FRAMES[side]
        self.client = connect()
        self.body = load_pr2(self.client, movable=robot.joint_names)
        self.link = self.body.link_index[PR2_WRIST_FRAMES[side]]
        self.indices = [self.body.joint_index[n] for n in robot.joint_names]
        lower = np.where(robot.continuous, -2 * math.pi, robot.lower)
        upper = np.where(robot.continuous, 2 * math.pi, robot.upper)
        self.lower, self.upper = lower.tolist(), upper.tolist()
        self.ranges = (upper - lower).tolist()

    def __call__(self, target: pin.SE3, seed: np.ndarray, k: int):
        p = self.p
        started = time.perf_counter()
        self.body.set_joint_positions(self.robot.joint_names, seed)
        xyzw = pin.Quaternion(target.rotation).coeffs().tolist()
        positions = seed.copy()
        iterations = 0
        while time.perf_counter() - started < BUDGET_S:
            limits = (
                {"lowerLimits": self.lower, "upperLimits": self.upper, "jointRanges": self.ranges,
                 "restPoses": positions.tolist()}
                if self.null_space else {}
            )
            solution = p.calculateInverseKinematics(
                self.body.body, self.link, target.translation.tolist(), xyzw,
                maxNumIterations=50, residualThreshold=1e-7, physicsClientId=self.client, **limits,
            )
            iterations += 1
            positions = np.array(solution[: len(self.indices)])
            self.body.set_joint_positions(self.robot.joint_names, positions)
            pos, rot = errors(self.robot, positions, self.frame, target)
            if pos <= TOL and rot <= TOL:
                break
        return positions, iterations


# -- the protocol ----------------------------------------------------------------------------


def stats(records: list[tuple[bool, bool, float, int]]) -> dict:
    ok = np.array([r[0] for r in records])
    inside = np.array([r[1] for r in records])
    ms = np.array([r[2] for r in records]) * 1e3
    its = np.array([r[3] for r in records])
    return {
        "success_rate": float(ok.mean()),
        "within_limits_rate": float(inside.mean()),
        "success_within_limits_rate": float((ok & inside).mean()),
        "mean_ms": float(ms.mean()),
        "median_ms": float(np.median(ms)),
        "p95_ms": float(np.percentile(ms, 95)),
        "mean_iterations": float(its.mean()),
        "targets": int(len(records)),
    }


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--targets", type=int, default=1000, help="targets per arm")
    parser.add_argument("--arms", default="right,left")
    parser.add_argument("--json", type=Path, help="write the results here")
    parser.add_argument("--backends", default="", help="extra cutpour QP backends to measure, comma-separated")
    parser.add_argument("--no-pink", action="store_true")
    parser.add_argument("--no-tracik", action="store_true")
    parser.add_argument("--no-pybullet", action="store_true")
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()

    from cutpour.kinematics import DEFAULT_SOLVER

    solvers = ["cutpour"] + [f"cutpour[{b}]" for b in args.backends.split(",") if b]
    try:
        import trac_ik  # noqa: F401

        if not args.no_tracik:
            solvers.append("trac-ik")
    except ImportError:
        print("TRAC-IK is not installed (pip install -e '.[bench]'): its column is skipped", file=sys.stderr)
    try:
        import pink  # noqa: F401

        has_pink = not args.no_pink
    except ImportError:
        has_pink = False
        print("pink is not installed (pip install -e '.[bench]'): its column is skipped", file=sys.stderr)
    if has_pink:
        solvers.append("pink")
    if not args.no_pybullet:
        solvers += ["pybullet", "pybullet[null-space]"]

    records: dict[str, list] = {s: [] for s in solvers}
    per_arm: dict[str, dict] = {}
    for side in args.arms.split(","):
        robot = RobotModel.pr2(joints=PR2_ARM_JOINTS[side])
        frame = PR2_WRIST_FRAMES[side]
        seed = robot.neutral()
        rng = np.random.default_rng(args.seed + (0 if side == "right" else 1))
        targets = [robot.frame_pose(robot.random_positions(rng), frame) for _ in range(args.targets)]
        runners = {}
        for s in solvers:
            if s == "cutpour":
                runners[s] = lambda t, sd, k, b=DEFAULT_SOLVER: run_cutpour(robot, frame, t, sd, k, b)
            elif s.startswith("cutpour["):
                runners[s] = lambda t, sd, k, b=s[8:-1]: run_cutpour(robot, frame, t, sd, k, b)
            elif s == "pink":
                runners[s] = PinkSolver(robot, frame)
            elif s == "trac-ik":
                runners[s] = TracIkSolver(robot, side)
            elif s.startswith("pybullet"):
                runners[s] = PyBulletSolver(robot, side, null_space=s.endswith("[null-space]"))
        arm_records: dict[str, list] = {s: [] for s in solvers}
        for s in solvers:  # one solver after the other over the same targets, as TRAC-IK's benchmark
            for k, target in enumerate(targets):
                started = time.perf_counter()
                positions, iterations = runners[s](target, seed, k)
                elapsed = time.perf_counter() - started
                pos, rot = errors(robot, positions, frame, target)
                inside = robot.within_limits(positions, LIMIT_TOL)
                arm_records[s].append((pos <= TOL and rot <= TOL, inside, elapsed, iterations))
        for s in solvers:
            records[s].extend(arm_records[s])
        per_arm[side] = {s: stats(arm_records[s]) for s in solvers}

    results = {s: stats(records[s]) for s in solvers}
    results["per_arm"] = per_arm
    results["protocol"] = {
        "targets_per_arm": args.targets, "tolerance": TOL, "budget_ms": BUDGET_S * 1e3,
        "cutpour_backend": DEFAULT_SOLVER, "machine": platform.processor() or platform.machine(),
        "python": platform.python_version(),
    }

    print("| solver | arm | success | within limits | mean ms | median ms | p95 ms | iterations |")
    print("|---|---|---|---|---|---|---|---|")
    for side, table in per_arm.items():
        for s, r in table.items():
            print(
                f"| {s} | {side} | {r['success_rate'] * 100:.2f}% | {r['within_limits_rate'] * 100:.2f}% | "
                f"{r['mean_ms']:.3f} | {r['median_ms']:.3f} | {r['p95_ms']:.3f} | {r['mean_iterations']:.1f} |"
            )
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps(results, indent=2) + "\n")
        print(f"wrote {args.json}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
