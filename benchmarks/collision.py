#!/usr/bin/env python3
"""Collision checking cost, measured, never asserted:

1. per configuration: one arm's links (and a held knife) against bread_island's scene (the
   kitchen's furniture, the loaf, the knife), the first pass and coal's exact distances;
2. per motion: every motion check of a bread_island and a pour_front run (the configurations
   of its path, no point moving more than 1 cm between two; how many of them it checked, the
   rest skipped by the clearance of those it did; and its time);
3. IK with the distance constraints against IK without: random gripper targets just above the
   island from the arm's start (mean, p95, how often each ends clear of the island).

    python benchmarks/collision.py [--configs 200] [--targets 100] [--json benchmarks/results/collision.json]
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def _stats(values: list[float]) -> dict:
    ms = sorted(v * 1000 for v in values)
    return {"n": len(ms), "mean_ms": round(statistics.fmean(ms), 3),
            "p95_ms": round(ms[min(len(ms) - 1, int(0.95 * len(ms)))], 3)}


def per_configuration(configs: int) -> dict:
    import pinocchio as pin

    from cutpour.kinematics import PR2_ARM_JOINTS, RobotModel
    from cutpour.kinematics.collision import Allowance, CollisionScene, Shape
    from cutpour.files.scenario import load_scenario
    from cutpour.geometry import furniture_boxes

    loaded = load_scenario("bread_island")
    robot = RobotModel.pr2()
    scene = CollisionScene(robot)
    base = loaded.scenario.robot.base
    scene.set_base(pin.SE3(pin.rpy.rpyToMatrix(0, 0, np.radians(base.yaw_deg)), np.array([*base.xy, 0.0])))
    obstacles = [(b.part_of, Shape.box(b.half), pin.SE3(np.eye(3), np.array(b.center)))
                 for b in furniture_boxes(loaded.kitchen)]
    obstacles += [("bread", Shape.box([0.131, 0.0485, 0.0325]), pin.SE3(np.eye(3), np.array([-0.95, 0.85, 0.9325])))]
    scene.set_obstacles(obstacles)
    scene.hold("right", "knife", Shape.box([0.006, 0.186, 0.0175]),
               pin.SE3(np.eye(3), np.array([0.0, -0.06, 0.015])))
    mask = robot.joint_mask(PR2_ARM_JOINTS["right"])
    rng = np.random.default_rng(0)
    samples = [np.where(mask, robot.random_positions(rng), robot.neutral()) for _ in range(configs)]
    times = []
    for positions in samples:
        started = time.perf_counter()
        scene.proximities(positions, Allowance(), mask, within=0.0)
        times.append(time.perf_counter() - started)
    return {"bodies": len(scene.moving_bodies(mask)), "obstacles": len(scene.obstacles), **_stats(times)}


def per_motion(names: list[str]) -> dict:
    from cutpour.kinematics.collision import CollisionScene
    from cutpour.running.scenario_run import RunOptions, run_scenario

    original = CollisionScene.check_path
    motions: list[tuple[int, float, int]] = []

    def timed(self, waypoints, allowance, stop_at_first=True):  # noqa: ANN001, ANN202
        started = time.perf_counter()
        result = original(self, waypoints, allowance, stop_at_first)
        motions.append((result.checks, time.perf_counter() - started, len(self.configurations(waypoints))))
        return result

    CollisionScene.check_path = timed
    rows = {}
    try:
        with tempfile.TemporaryDirectory() as folder:
            for name in names:
                motions.clear()
                started = time.perf_counter()
                report, _, _ = run_scenario(name, RunOptions(out=Path(folder) / name))
                wall = time.perf_counter() - started
                checks = [c for c, _, _ in motions]
                rows[name] = {"status": report.status, "wall_s": round(wall, 2), "motion_checks": len(motions),
                              "configurations_per_motion": round(statistics.fmean(n for _, _, n in motions), 1),
                              "checked_per_motion": round(statistics.fmean(checks), 1),
                              "most_checked": max(checks), **_stats([t for _, t, _ in motions]),
                              "checking_s": round(sum(t for _, t, _ in motions), 2)}
    finally:
        CollisionScene.check_path = original
    return rows


def ik_with_and_without(targets: int) -> dict:
    import pinocchio as pin

    from cutpour.kinematics import PR2_ARM_JOINTS, FrameTask, RobotModel, solve_pose
    from cutpour.kinematics.collision import Allowance, CollisionScene, Shape
    from cutpour.geometry import furniture_boxes
    from cutpour.files.scenario import load_scenario

    loaded = load_scenario("bread_island")
    robot = RobotModel.pr2()
    scene = CollisionScene(robot)
    base = loaded.scenario.robot.base
    base_pose = pin.SE3(pin.rpy.rpyToMatrix(0, 0, np.radians(base.yaw_deg)), np.array([*base.xy, 0.0]))
    scene.set_base(base_pose)
    scene.set_obstacles([(b.part_of, Shape.box(b.half), pin.SE3(np.eye(3), np.array(b.center)))
                         for b in furniture_boxes(loaded.kitchen)])
    mask = robot.joint_mask(PR2_ARM_JOINTS["right"])
    start = robot.parked(robot.neutral())
    start[robot.joint_index("torso_lift_joint")] = loaded.scenario.robot.torso
    allowance = Allowance()
    rng = np.random.default_rng(1)
    rows = {"plain": [], "with constraints": []}
    clear = {"plain": 0, "with constraints": 0}
    reached = {"plain": 0, "with constraints": 0}
    down = pin.SE3(np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]]), np.zeros(3))
    for _ in range(targets):
        # a gripper pointing down 2 to 12 cm above the island, within the right arm's reach
        point = np.array([rng.uniform(-1.05, -0.75), rng.uniform(0.55, 1.05), rng.uniform(0.92, 1.02)])
        target = base_pose.actInv(pin.SE3(down.rotation, point))
        for kind, avoid in (("plain", None), ("with constraints",
                                              lambda q: scene.constraints(q, allowance, mask))):
            started = time.perf_counter()
            result = solve_pose(robot, [FrameTask("r_gripper_tool_frame", target)], start, active=mask,
                                max_iterations=400, tolerance_m=1e-4, tolerance_rad=1e-3, avoid=avoid)
            rows[kind].append(time.perf_counter() - started)
            if result.success:
                reached[kind] += 1
                hit = [p for p in scene.proximities(result.positions, allowance, mask, within=0.0) if p.colliding]
                clear[kind] += not hit
    return {kind: {**_stats(times), "reached": reached[kind], "reached_and_clear": clear[kind]}
            for kind, times in rows.items()}


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--configs", type=int, default=200)
    parser.add_argument("--targets", type=int, default=100)
    parser.add_argument("--json", type=Path)
    args = parser.parse_args(argv)
    sys.path.insert(0, str(ROOT))
    results = {"per_configuration": per_configuration(args.configs),
               "per_motion": per_motion(["bread_island", "pour_front"]),
               "ik": ik_with_and_without(args.targets)}
    print(json.dumps(results, indent=2))
    if args.json:
        args.json.write_text(json.dumps(results, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
