"""The collision model (Pinocchio + coal, the URDF meshes' convex hulls) agrees with
PyBullet's closest points on the same URDF; motions are checked finely enough; a motion
through the counter is refused, naming both bodies and the depth; IK with distance
constraints keeps the arm out of the counter that plain IK puts it into."""

from __future__ import annotations

import math

import numpy as np
import pinocchio as pin
import pybullet
import pytest

from cutpour.kinematics import PR2_ARM_JOINTS, MotionError, cartesian_motion, joint_motion
from cutpour.kinematics.collision import (CHECK_STEP_M, SAFETY_MARGIN_M, TOUCH, Allowance, CollisionModel,
                                          CollisionScene, Shape, pr2_srdf_path)
from cutpour.world.pr2 import load_pr2

HALF = np.array([0.45, 1.1, 0.45])  # the island's half extents (m)


def _pybullet_clearance(positions: np.ndarray, names: tuple, centre: np.ndarray, link: str | None = None) -> float:
    client = pybullet.connect(pybullet.DIRECT)
    try:
        body = load_pr2(client)
        body.set_joint_positions(names, positions)
        shape = pybullet.createCollisionShape(pybullet.GEOM_BOX, halfExtents=HALF.tolist(), physicsClientId=client)
        box = pybullet.createMultiBody(0, shape, -1, centre.tolist(), physicsClientId=client)
        index = body.link_index[link] if link else -2
        points = pybullet.getClosestPoints(body.body, box, 1.0, index, -1, physicsClientId=client) if link else \
            pybullet.getClosestPoints(body.body, box, 1.0, physicsClientId=client)
        return min(p[8] for p in points)
    finally:
        pybullet.disconnect(client)


@pytest.mark.parametrize("gap_m", [0.045, 0.025, -0.015])
def test_clearance_to_a_counter_agrees_with_pybullet(pr2, gap_m: float) -> None:
    centre = np.array([0.83 - (0.045 - gap_m), 0.0, 0.45])  # the island ahead, moved closer
    model = CollisionModel(pr2)
    model.add_box("island", pin.SE3(np.eye(3), centre), HALF)
    parked = pr2.parked(pr2.neutral())
    found = model.clearance(parked)
    assert found.obstacle == "island" and found.body == "base_link"
    assert found.distance_m == pytest.approx(_pybullet_clearance(parked, pr2.joint_names, centre), abs=0.002)
    assert (found.distance_m < 0) == (gap_m < 0)  # inside is negative, in both


@pytest.mark.parametrize("link", ["r_upper_arm_link", "r_forearm_link", "r_gripper_palm_link"])
def test_every_link_hull_agrees_with_pybullet_near_the_counter(pr2, link: str) -> None:
    """Arm configurations with ``link`` near a counter top: coal and PyBullet measure the same
    distance, to 3 mm (a hull taken from the mesh's vertices without qhull was 10 cm off)."""
    rng = np.random.default_rng(3)
    scene = CollisionScene(pr2, self_collisions=False)
    checked = 0
    for _ in range(200):
        positions = np.where(pr2.joint_mask(PR2_ARM_JOINTS["right"]), pr2.random_positions(rng), pr2.neutral())
        pin.forwardKinematics(pr2.model, pr2.data, pr2.to_q(positions))
        pin.updateFramePlacements(pr2.model, pr2.data)
        height = pr2.data.oMf[pr2.model.getFrameId(link)].translation[2]
        centre = np.array([0.9, 0.0, height - 0.47])  # its top 2 cm under the link's frame
        scene.set_obstacles([("counter", Shape.box(HALF), pin.SE3(np.eye(3), centre))])
        mine = [p for p in scene.proximities(positions, Allowance(), None, within=0.1) if p.body == link]
        if not mine:
            continue
        theirs = _pybullet_clearance(positions, pr2.joint_names, centre, link)
        if -0.02 < theirs < 0.05:
            assert mine[0].distance_m == pytest.approx(theirs, abs=0.003)
            checked += 1
        if checked >= 4:
            break
    assert checked >= 2


def test_the_srdf_leaves_out_the_pairs_that_always_touch(pr2) -> None:
    assert pr2_srdf_path().is_file()
    scene = CollisionScene(pr2, self_collisions=True)
    links = len(scene.links)
    assert 0 < len(scene.self_pairs) < links * (links - 1) // 2  # the SRDF took its disabled pairs out
    parked = scene.clearance(pr2.parked(pr2.neutral()), within=1.0)
    assert 0.02 < parked.distance_m < 0.5  # the parked arms are clear of the rest of the robot


def _forward(pr2, lift: float) -> np.ndarray:
    """The right arm stretched forward over the counter, lowered by ``lift`` (rad): at 0 the
    gripper is 34 cm above the counter's top, at 1 rad 47 cm under it."""
    positions = pr2.parked(pr2.neutral())
    for name, value in (("r_shoulder_pan_joint", 0.0), ("r_upper_arm_roll_joint", 0.0), ("r_elbow_flex_joint", -0.3),
                        ("r_shoulder_lift_joint", lift)):
        positions[pr2.joint_index(name)] = value
    return positions


def _counter_scene(pr2, top_m: float = 0.75) -> CollisionScene:
    scene = CollisionScene(pr2)
    scene.set_obstacles([("island", Shape.box(HALF), pin.SE3(np.eye(3), np.array([0.83, 0.0, top_m - HALF[2]])))])
    return scene


def test_a_motion_through_the_counter_is_refused_naming_both_and_the_depth(pr2) -> None:
    scene = _counter_scene(pr2)
    parked, down = _forward(pr2, 0.0), _forward(pr2, 1.0)  # the arm swung down into the counter
    check = scene.check_path(joint_motion(pr2, parked, down).positions, Allowance(), stop_at_first=False)
    assert check.collision is not None and check.collision.distance_m < -0.1  # the deepest on the way
    words = check.collision.describe()
    assert words.startswith("the right ") and "mm into the island" in words
    assert scene.check_path(np.array([parked, parked]), Allowance()).collision is None


def test_an_allowed_contact_is_no_collision(pr2) -> None:
    scene = _counter_scene(pr2)
    down = _forward(pr2, 0.55)  # the gripper in the counter, the forearm not yet
    found = scene.proximities(down, Allowance(), None, within=0.0)
    gripper = [p for p in found if p.body.startswith("r_gripper")]
    assert gripper and all(p.colliding for p in gripper)
    allowed = Allowance({("right gripper", "island"): TOUCH})
    assert not [p for p in scene.proximities(down, allowed, None, within=0.0) if p.body.startswith("r_gripper")]


def test_checks_are_close_enough_that_no_point_moves_more_than_a_centimetre(pr2) -> None:
    """The configurations a path check visits: between two, no hull vertex of any moving
    link moves further than CHECK_STEP_M."""
    scene = CollisionScene(pr2)
    parked = pr2.parked(pr2.neutral())
    goal = parked.copy()
    for name, delta in (("r_shoulder_pan_joint", 1.0), ("r_elbow_flex_joint", 0.8), ("r_wrist_flex_joint", -0.9)):
        goal[pr2.joint_index(name)] += delta
    goal = pr2.clip(goal)
    configurations = scene.configurations(joint_motion(pr2, parked, goal).positions)
    moving = scene.moving_bodies(np.abs(goal - parked) > 0)

    def vertices(positions: np.ndarray) -> np.ndarray:
        pin.forwardKinematics(pr2.model, pr2.data, pr2.to_q(positions))
        return np.concatenate([np.asarray([(pr2.data.oMi[b.joint] * b.placement).act(p) for p in b.geometry.points()])
                               for b in moving])

    points = [vertices(q) for q in configurations]
    steps = [float(np.max(np.linalg.norm(b - a, axis=1))) for a, b in zip(points, points[1:])]
    assert max(steps) <= CHECK_STEP_M
    assert len(configurations) > 20  # a 1 rad swing of the shoulder is not checked at its ends only


def _line_into_the_counter(pr2):
    """A counter 0.70 m high, the right arm's joints, the parked arms, the gripper frame and a
    goal for it 8 cm under the counter's top."""
    scene = _counter_scene(pr2, top_m=0.70)
    start = pr2.parked(pr2.neutral())
    frame = "r_gripper_tool_frame"
    reach = pin.SE3(pr2.frame_pose(start, frame).rotation, np.array([0.75, -0.2, 0.62]))
    return scene, pr2.joint_mask(PR2_ARM_JOINTS["right"]), start, frame, reach


def test_ik_with_distance_constraints_keeps_the_arm_out_of_the_counter(pr2) -> None:
    """A straight line of the gripper down into the counter: without constraints the arm goes
    in; with them no waypoint comes nearer the counter than the margin (the line stops short)."""
    scene, mask, start, frame, reach = _line_into_the_counter(pr2)
    plain = cartesian_motion(pr2, start, {frame: reach}, active=mask, max_joint_step_rad=0.5)
    assert scene.clearance(plain.final, moving=mask).distance_m < 0
    allowance = Allowance()

    def avoid(positions: np.ndarray):
        return scene.constraints(positions, allowance, mask)

    try:
        kept = cartesian_motion(pr2, start, {frame: reach}, active=mask, max_joint_step_rad=0.5, avoid=avoid)
        waypoints = kept.positions
    except MotionError as error:
        assert "out of reach" in error.reason
        waypoints = None
    if waypoints is not None:
        assert min(scene.clearance(q, moving=mask).distance_m for q in waypoints) >= SAFETY_MARGIN_M - 0.001


def test_a_held_object_is_checked_with_its_gripper(pr2) -> None:
    scene = _counter_scene(pr2)
    reach = _forward(pr2, 0.2)  # the gripper 25 cm over the counter
    moving = pr2.joint_mask(PR2_ARM_JOINTS["right"])
    assert not [p for p in scene.proximities(reach, Allowance(), moving, within=0.0) if p.colliding]
    # a post held in the gripper, reaching 40 cm down from it, goes into the counter
    gripper = pr2.frame_pose(reach, "r_gripper_tool_frame")
    post = pin.SE3(np.eye(3), gripper.translation + np.array([0.0, 0.0, -0.2]))
    scene.hold("right", "stick", Shape.box([0.01, 0.01, 0.2]), gripper.actInv(post))
    hits = [p for p in scene.proximities(reach, Allowance(), moving, within=0.0) if p.colliding]
    assert any(p.body == "stick" and p.obstacle == "island" for p in hits)
    scene.let_go("right")
    assert not any(p.body == "stick" for p in scene.proximities(reach, Allowance(), moving, within=0.0))


def test_proximity_words() -> None:
    from cutpour.kinematics.collision import Proximity

    assert Proximity(-0.12, "r_upper_arm_link", "sink_area").describe() == \
        "the right upper arm would pass 120 mm into the sink_area"
    assert "keeps 5 mm" in Proximity(0.002, "cup1", "cup2").describe()
    assert not math.isinf(SAFETY_MARGIN_M)


def test_a_line_the_counter_holds_back_says_what_held_it(pr2) -> None:
    """The IK of a straight line into the counter stops at the margin: the failure names the
    pair that held it there, not only the millimetres left; one that nothing held names none."""
    from cutpour.planning.arm import held_back
    from cutpour.planning.scene import Guard

    scene, mask, start, frame, reach = _line_into_the_counter(pr2)
    guard = Guard(scene, Allowance(), mask)
    with pytest.raises(MotionError) as stopped:
        cartesian_motion(pr2, start, {frame: reach}, active=mask, max_joint_step_rad=0.5, avoid=guard.constraints)
    words = held_back(guard, stopped.value)
    assert words.startswith(" (held back keeping clear: the right ") and "the island" in words, words
    assert held_back(guard, MotionError("out of reach", positions=start)) == ""  # parked, nothing near
    assert held_back(guard, MotionError("out of reach")) == ""


def _rotation(rng: np.random.Generator) -> np.ndarray:
    return pin.Quaternion(*rng.normal(size=4)).normalized().matrix()


def test_the_first_pass_spares_coal_only_pairs_it_would_find_too_far(pr2, monkeypatch) -> None:
    """What proximities answers, for the right arm and a held post about a counter and a shelf,
    is what coal says of every pair: the bounding spheres leave out only pairs that are further
    than asked (the answer of a scene whose first pass keeps every pair), in collision (0) or
    near."""
    from cutpour.kinematics import collision

    scene = _counter_scene(pr2)
    scene.set_obstacles([("island", Shape.box(HALF), pin.SE3(np.eye(3), np.array([0.83, 0.0, 0.75 - HALF[2]]))),
                         ("shelf", Shape.cylinder(0.2, 0.04), pin.SE3(_rotation(np.random.default_rng(1)),
                                                                      np.array([0.6, -0.4, 1.1])))])
    reach = _forward(pr2, 0.2)
    scene.hold("right", "post", Shape.box([0.01, 0.01, 0.2]), pin.SE3(np.eye(3), np.array([0.0, 0.0, -0.2])))
    rng = np.random.default_rng(5)
    mask = pr2.joint_mask(PR2_ARM_JOINTS["right"])
    configurations = [np.where(mask, pr2.random_positions(rng), reach) for _ in range(60)]

    def answers(within: float) -> list[list[tuple]]:
        return [[(p.distance_m, p.body, p.obstacle, p.floor_m) for p in scene.proximities(q, Allowance(), mask, within)]
                for q in configurations]

    passed = {within: answers(within) for within in (0.0, 0.05, 0.2)}
    monkeypatch.setattr(collision, "_FIRST_PASS_SLACK_M", math.inf)
    for within, found in passed.items():
        assert found == answers(within)
    counts = [sum(len(f) for f in passed[within]) for within in (0.0, 0.05, 0.2)]
    assert counts[2] > counts[1] > counts[0] > 0 and counts[1] > 20  # pairs in collision and near ones were found


def _every_configuration(scene: CollisionScene, path: np.ndarray, allowance: Allowance):
    """What a check that visits every configuration finds: the first in collision, and where."""
    moving = np.any(np.abs(path - path[0]) > 1e-12, axis=0)
    for index, positions in enumerate(scene.configurations(path)):
        hits = [p for p in scene.proximities(positions, allowance, moving, within=0.0) if p.colliding]
        if hits:
            return hits[0], index
    return None, -1


def test_a_path_check_skips_only_configurations_its_clearance_proves_clear(pr2) -> None:
    """A check skips the configurations nearer to a checked one than its clearance: over random
    motions of both arms (a knife in the right gripper, self-collisions on, a counter close by)
    it finds the same first collision at the same configuration as a check of every one, and
    visits fewer of them where the arms keep clear."""
    scene = _counter_scene(pr2, top_m=0.70)
    parked = pr2.parked(pr2.neutral())
    gripper = pr2.frame_pose(parked, "r_gripper_tool_frame")
    scene.hold("right", "knife", Shape.box([0.006, 0.15, 0.0175]),
               gripper.actInv(pin.SE3(np.eye(3), gripper.translation + np.array([0.0, 0.0, -0.1]))))
    mask = pr2.joint_mask(PR2_ARM_JOINTS["right"]) | pr2.joint_mask(PR2_ARM_JOINTS["left"])
    rng = np.random.default_rng(11)
    collided = clear = skipped = 0
    for k in range(40):
        # anywhere the joints go (most of them into something), or a swing of the parked arms
        goal = np.where(mask, pr2.random_positions(rng), parked) if k % 2 else \
            pr2.clip(np.where(mask, parked + rng.uniform(-0.6, 0.6, parked.shape), parked))
        path = joint_motion(pr2, parked, goal).positions
        check = scene.check_path(path, Allowance())
        first, at = _every_configuration(scene, path, Allowance())
        assert check.at == at
        assert (check.collision is None) == (first is None)
        if first is not None:
            assert (check.collision.body, check.collision.obstacle) == (first.body, first.obstacle)
            assert check.collision.distance_m == first.distance_m
            collided += 1
        else:
            clear += 1
            skipped += check.checks < len(scene.configurations(path))
    assert collided >= 5 and clear >= 5  # both kinds of motion were among them
    assert skipped == clear  # every clear one was checked at fewer configurations than it has


def test_a_hand_in_a_post_collides_in_every_configuration_over_its_pose_and_only_it_counts(pr2) -> None:
    """``fixed_collision``: the palm and fingers are where the gripper's pose puts them, so a
    post they are in is in the way of every arm configuration reaching that pose (IK from many
    starts finds other configurations, all of them in it). A post the forearm alone is in is
    no such proof: the hand at that pose is clear of it."""
    from cutpour.kinematics import FrameTask, solve_pose

    mask = pr2.joint_mask(PR2_ARM_JOINTS["right"])
    reach = _forward(pr2, 0.2)
    wrist = pr2.model.frames[pr2.frame_id("r_gripper_tool_frame")].parentJoint
    pose = pr2.frame_pose(reach, "r_gripper_tool_frame")
    palm = (pr2.frame_pose(reach, "r_gripper_palm_link").translation + pose.translation) / 2  # between the fingers' roots
    forearm = pr2.frame_pose(reach, "r_forearm_roll_link").translation
    scene = CollisionScene(pr2)
    scene.set_obstacles([("post", Shape.box([0.02, 0.02, 0.3]), pin.SE3(np.eye(3), palm))])
    found = scene.fixed_collision(reach, Allowance(), mask, wrist, deeper_than=0.002)
    assert found is not None and found.obstacle == "post" and found.body.startswith("r_gripper")
    rng = np.random.default_rng(5)
    others = 0
    for _ in range(12):
        start = np.where(mask, pr2.random_positions(rng), reach)
        result = solve_pose(pr2, [FrameTask("r_gripper_tool_frame", pose)], start, active=mask, tolerance_m=1e-4,
                            tolerance_rad=1e-3)
        if not result.success:
            continue
        others += not np.allclose(result.positions, reach, atol=0.05)
        assert any(p.colliding and p.obstacle == "post"
                   for p in scene.proximities(result.positions, Allowance(), mask, within=0.0))
    assert others >= 2  # the proof was put to other configurations, not the same one again
    scene.set_obstacles([("post", Shape.box([0.03, 0.03, 0.3]), pin.SE3(np.eye(3), forearm))])
    assert any(p.colliding and p.obstacle == "post" for p in scene.proximities(reach, Allowance(), mask, within=0.0))
    assert scene.fixed_collision(reach, Allowance(), mask, wrist) is None
    # what the other gripper holds stays where it is while this arm moves: in the hand's way too
    scene.set_obstacles([])
    left = pr2.frame_pose(reach, "l_gripper_tool_frame")
    scene.hold("left", "stick", Shape.box([0.02, 0.02, 0.1]), left.actInv(pin.SE3(np.eye(3), palm)))
    found = scene.fixed_collision(reach, Allowance(), mask, wrist)
    assert found is not None and found.body.startswith("r_gripper") and found.obstacle == "stick"
    # what this hand holds moves with it, but the elbow it is in moves with the arm's joints
    scene.let_go("left")
    scene.hold("right", "stick", Shape.box([0.02, 0.02, 0.1]), pose.actInv(pin.SE3(np.eye(3), forearm)))
    assert any(p.colliding and {p.body, p.obstacle} == {"stick", "r_elbow_flex_link"}
               for p in scene.proximities(reach, Allowance(), mask, within=0.0))
    assert scene.fixed_collision(reach, Allowance(), mask, wrist) is None
