#!/usr/bin/env python3
"""Collision checking cost: the clearance between the PR2's collision meshes (Pinocchio +
coal) and the built-in kitchen's furniture as boxes, per configuration and per motion (a
joint motion sampled so that no joint moves more than 0.01 rad between checks, about 1 cm at
the hand). Measured, never asserted.

    python benchmarks/collision.py [--configs 200]
"""

from __future__ import annotations

import argparse
import statistics
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--configs", type=int, default=200)
    args = parser.parse_args(argv)
    sys.path.insert(0, str(ROOT))
    import pinocchio as pin

    from cutpour.kinematics import RobotModel, joint_motion
    from cutpour.kinematics.collision import CollisionModel
    from cutpour.scenario import load_scenario

    loaded = load_scenario("bread_island")
    robot = RobotModel.pr2()
    model = CollisionModel(robot)
    base = pin.SE3(pin.rpy.rpyToMatrix(0, 0, np.radians(loaded.scenario.robot.base.yaw_deg)),
                   np.array([*loaded.scenario.robot.base.xy, 0.0]))
    kitchen = loaded.kitchen
    for name, surface in kitchen.surfaces.items():
        centre = np.array([*surface.center, surface.height / 2])
        model.add_box(name, base.actInv(pin.SE3(np.eye(3), centre)), np.array([*surface.size, surface.height]) / 2)
    for i, wall in enumerate(kitchen.walls):
        centre = np.array([*wall.center, wall.height / 2])
        model.add_box(f"wall{i}", base.actInv(pin.SE3(np.eye(3), centre)), np.array([*wall.size, wall.height]) / 2)
    rng = np.random.default_rng(0)
    configs = [robot.random_positions(rng) for _ in range(args.configs)]
    times = []
    for q in configs:
        started = time.perf_counter()
        model.clearance(q)
        times.append((time.perf_counter() - started) * 1000)
    motion = joint_motion(robot, robot.parked(robot.neutral()), configs[0])
    steps = int(np.ceil(np.abs(motion.positions[-1] - motion.positions[0]).max() / 0.01)) + 1
    started = time.perf_counter()
    for s in np.linspace(0.0, motion.duration, steps):
        model.clearance(motion.sample(s))
    per_motion = (time.perf_counter() - started) * 1000
    p95 = float(np.percentile(times, 95))
    print(f"{model.links} robot meshes x {len(model.obstacles)} boxes: clearance {statistics.mean(times):.2f} ms "
          f"mean, {p95:.2f} ms p95 per configuration ({args.configs} random ones); a joint motion of "
          f"{motion.duration:.2f} s checked at {steps} configurations: {per_motion:.0f} ms")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
