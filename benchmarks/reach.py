#!/usr/bin/env python3
"""Reach envelope: how far in from a worktop's edge the PR2, its base standing at that edge as
the resolvers place it, takes something from above (a top grasp, fingers down) clear of the
worktop, per arm and torso height. Measured, never asserted.

    python benchmarks/reach.py [--json benchmarks/results/reach.json] [--turned]

The base faces the edge with its centre STAND_OFF_M outside it (with ``--turned``: the arm's
side to the edge, as far off it as the parked arms need, as ``stand_candidates`` puts a base
to take a thing further in; lateral is then along the edge, positive ahead of the robot for
the right arm and behind it for the left); the point is on the worktop
at DEPTHS_M in from the edge and at LATERAL_M to the side of the base's centre (positive to
the robot's left); the grasp is straight down, 2 cm over the top (a knife's grip), closing
across or along the edge, straight down or tipped as pick_up tips it. A point counts as reached when the IK puts the gripper there with
no link within the safety margin of the worktop (a box from the floor up, as the planner
sees a counter) or of the other arm, parked.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
import pinocchio as pin
import yaml

from cutpour.kinematics import PR2_ARM_JOINTS, PR2_GRIPPER_FRAMES, FrameTask, RobotModel, solve_pose
from cutpour.kinematics.base_motion import base_placement
from cutpour.kinematics.base_planner import standable
from cutpour.kinematics.collision import Allowance, CollisionScene, Shape
from cutpour.kinematics.robot import PR2_TORSO
from cutpour.planning.poses import down_pose
from cutpour.planning.reach import REACH_TOLERANCE
from cutpour.planning.standing import STAND_OFF_M, TURNED_BACK_OFF_M, TURNED_TO

DEPTHS_M = np.round(np.arange(0.10, 0.62, 0.02), 3)
LATERAL_M = (-0.3, -0.15, 0.0, 0.15, 0.3)
TORSOS_M = (0.2, 0.31)
GRASP_ABOVE_M = 0.02
#: The grasp straight down, and tipped as pick_up tips it when straight down does not reach (deg).
TIPS_DEG = (0.0, 20.0, -20.0, 35.0, -35.0)


def _reached(robot: RobotModel, scene: CollisionScene, allowed: Allowance, arm: str, mask: np.ndarray,
             start: np.ndarray, point: np.ndarray, tips: tuple[float, ...]) -> bool:
    """Whether ``arm`` takes something at ``point`` from above (closing along either axis of
    the worktop, tipped about the closing axis by one of ``tips``), clear of everything."""
    for closing in ([0.0, 1.0, 0.0], [1.0, 0.0, 0.0]):
        for tip in tips:
            grasp = down_pose(point, np.array(closing))
            grasp = pin.SE3(grasp.rotation @ pin.rpy.rpyToMatrix(0.0, np.radians(tip), 0.0), grasp.translation)
            result = solve_pose(robot, [FrameTask(PR2_GRIPPER_FRAMES[arm], scene.base.actInv(grasp))], start, active=mask,
                                max_iterations=400, **REACH_TOLERANCE)
            if result.success and not any(p.colliding for p in scene.proximities(result.positions, allowed, mask,
                                                                                within=0.0)):
                return True
    return False


def _stand(scene: CollisionScene, start: np.ndarray, arm: str | None) -> np.ndarray:
    """Where the base stands (x, y, yaw; the edge at x = STAND_OFF_M, the worktop beyond):
    facing it at the origin, or (``arm``) turned that arm's side to it, backed off by the
    first of TURNED_BACK_OFF_M at which the robot, arms parked, is clear of the worktop."""
    if arm is None:
        return np.zeros(3)
    free = standable(scene, start, None)
    for back in TURNED_BACK_OFF_M:
        pose = np.array([-back, 0.0, TURNED_TO[arm]])
        if free(pose):
            return pose
    raise SystemExit(f"no stand-off in {TURNED_BACK_OFF_M} clears the worktop with the {arm} side to it")


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--json", type=Path)
    parser.add_argument("--turned", action="store_true", help="the base with the arm's side to the edge")
    args = parser.parse_args()
    kitchen = yaml.safe_load((Path(__file__).resolve().parents[1] / "scenarios" / "kitchens" / "kitchen.yaml").read_text())
    surfaces = {name: float(s["height"]) for name, s in kitchen["surfaces"].items()}
    heights = sorted(set(surfaces.values()))
    robot = RobotModel.pr2()
    scene = CollisionScene(robot)
    allowed = Allowance()
    rows = []
    stands = {}
    for height in heights:
        # the worktop from its edge on, in the base frame (the base faces +x)
        scene.set_obstacles([("worktop", Shape.box([0.75, 2.0, height / 2]),
                              pin.SE3(np.eye(3), np.array([STAND_OFF_M + 0.75, 0.0, height / 2])))])
        for torso in TORSOS_M:
            start = robot.parked(robot.neutral(), ("left", "right"))
            start[robot.joint_index(PR2_TORSO)] = torso
            for arm in ("right", "left"):
                mask = robot.joint_mask(PR2_ARM_JOINTS[arm])
                base = _stand(scene, start, arm if args.turned else None)
                scene.set_base(base_placement(base))
                stands[(height, torso, arm)] = base
                for lateral in LATERAL_M:
                    deepest = {}
                    for tips in (TIPS_DEG[:1], TIPS_DEG):
                        reached = 0.0
                        for depth in DEPTHS_M:
                            along = lateral * (1.0 if not args.turned or arm == "right" else -1.0)
                            point = np.array([STAND_OFF_M + depth, base[1] + along, height + GRASP_ABOVE_M])
                            if _reached(robot, scene, allowed, arm, mask, start, point, tips):
                                reached = float(depth)
                        deepest[len(tips)] = reached
                    rows.append({"height_m": height, "torso_m": torso, "arm": arm, "lateral_m": lateral,
                                 "base": [round(float(v), 4) for v in base],
                                 "deepest_m": deepest[1], "deepest_tipped_m": deepest[len(TIPS_DEG)]})
    print("How far in from the edge a top grasp is reached (m; tipped up to 35 degrees in brackets), the base at the "
          + ("edge, the arm's side to it; lateral: along the edge, ahead of the right arm, behind the left"
             if args.turned else "edge; lateral: to the robot's left"))
    for (height, torso, arm), base in stands.items():
        print(f"  worktop {height:.2f} m, torso {torso:.2f} m, {arm} arm: base centre {STAND_OFF_M - base[0]:.3f} m off "
              f"the edge, turned {np.degrees(base[2]):.0f} deg")
    print("| worktop height m | torso m | arm | " + " | ".join(f"lateral {v:+.2f}" for v in LATERAL_M) + " |")
    print("|---|---|---|" + "---|" * len(LATERAL_M))
    for height in heights:
        for torso in TORSOS_M:
            for arm in ("right", "left"):
                cells = [next(r for r in rows if r["height_m"] == height and r["torso_m"] == torso
                              and r["arm"] == arm and r["lateral_m"] == v) for v in LATERAL_M]
                print(f"| {height:.2f} | {torso:.2f} | {arm} | "
                      + " | ".join(f"{c['deepest_m']:.2f} ({c['deepest_tipped_m']:.2f})" for c in cells) + " |")
    if args.json:
        args.json.parent.mkdir(parents=True, exist_ok=True)
        args.json.write_text(json.dumps({"surfaces": surfaces, "stand_off_m": STAND_OFF_M, "turned": args.turned,
                                         "rows": rows}, indent=2)
                             + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
