"""The world on its own: building a scene, grasp checks, cutting, and recorded frames."""

from __future__ import annotations

from pathlib import Path

import imageio.v2 as imageio
import numpy as np
import pybullet

from cutpour.files.scenario import load_scenario
from cutpour.world.camera import Recorder
from cutpour.world.scene import World


def _world(show_robot: bool = False) -> World:
    loaded = load_scenario("weisswurst_island")
    return World.build(loaded.scenario, loaded.kitchen, loaded.knowledge, show_robot=show_robot)


def test_objects_rest_on_their_surface() -> None:
    world = _world()
    try:
        world.step(1.0)
        top = world.kitchen.surfaces["island"].height
        for name, thing in world.objects.items():
            z = world.object_pose(name).translation[2]
            assert abs(z - (top + thing.half[2])) < 0.003, name
        assert "surface" in world.contacts("weisswurst")
    finally:
        world.close()


def test_a_split_makes_a_slice_of_the_measured_thickness() -> None:
    world = _world()
    try:
        food = world.objects["weisswurst"]
        world._split(food, food.half[0] - 0.02)  # 2 cm from the +x end
        assert world.cuts[-1].slice == "weisswurst_slice_1"
        assert abs(world.cuts[-1].thickness_m - 0.02) < 1e-9
        assert set(world.objects) == {"weisswurst", "weisswurst_slice_1", "knife"}
        assert abs(2 * world.objects["weisswurst"].half[0] - 0.09) < 1e-9  # the rest: 11 cm - 2 cm
    finally:
        world.close()


def test_the_recorder_draws_the_scene_shaded_and_captioned(tmp_path: Path) -> None:
    from cutpour.world.camera import CAPTION_HEIGHT_PX, HEIGHT, WIDTH, Renderer

    loaded = load_scenario("weisswurst_island")
    renderer = Renderer("tiny")  # the EGL plugin answers no questions about visual shapes
    world = World.build(loaded.scenario, loaded.kitchen, loaded.knowledge, show_robot=True,
                        before_bodies=renderer.attach)
    try:
        recorder = Recorder(world, tmp_path / "clip.webm", renderer)
        recorder.caption.leaf, recorder.caption.outcome = "slice_down", "slices 2"
        for tick in range(3):
            recorder.tick(tick / 15)
        recorder.close()
        shades = {tuple(round(c, 2) for c in shape[7]) for shape in pybullet.getVisualShapeData(
            world.robot.body, physicsClientId=world.client)}
    finally:
        world.close()
    assert (0.0, 0.0, 0.0, 1.0) not in shades and len(shades) >= 4  # the PR2 in its colours, not black
    reader = imageio.get_reader(tmp_path / "clip.webm")
    assert reader.count_frames() == 3 and recorder.frames == 3
    image = np.asarray(reader.get_data(0))
    assert image.shape[:2] == (HEIGHT, WIDTH) == (720, 1280)
    scene, band = image[CAPTION_HEIGHT_PX:].astype(float), image[:CAPTION_HEIGHT_PX].astype(float)
    assert scene.std() > 10  # not a blank frame
    assert band.mean() < scene.mean() / 2 and (band.min(axis=2) > 200).sum() > 200  # white words on a dark band


def test_the_sink_is_a_basin_that_things_fall_into() -> None:
    from cutpour.files.scenario import Placement

    loaded = load_scenario("pour_sink")
    objects = {**loaded.scenario.objects,
               "dropped": Placement(type="cup", pose={"xyz": [1.425, 1.55, 1.2]},  # over the basin
                                    contents={"particles": 0, "radius": 0.003}),
               "beside": Placement(type="cup", pose={"xyz": [1.425, 1.1, 0.946]})}  # just over the worktop
    scenario = loaded.scenario.model_copy(update={"objects": objects})
    world = World.build(scenario, loaded.kitchen, loaded.knowledge)
    try:
        world.step(1.0)
        sink, top = loaded.kitchen.sink, loaded.kitchen.surfaces["sink_area"].height
        half = world.objects["dropped"].half[2]
        assert abs(world.object_pose("dropped").translation[2] - (top - sink.depth + half)) < 0.003
        assert abs(world.object_pose("beside").translation[2] - (top + half)) < 0.003
        beads = world.contents["beside"]  # placed by pose, with its beads, which stay in it
        assert len(beads) == loaded.knowledge["cup"].contents.particles == world.beads_inside("beside")
    finally:
        world.close()


def test_a_locked_arm_does_not_follow_its_commands() -> None:
    from cutpour.kinematics import PR2_ARM_JOINTS, joint_motion

    world = _world()
    try:
        kin = world.kinematics
        lower, upper = kin.lower.copy(), kin.upper.copy()
        right = kin.joint_mask(PR2_ARM_JOINTS["right"])
        start = world.positions.copy()
        goal = start.copy()
        goal[right] += 0.2 * np.sign(kin.neutral()[right] - start[right] + 1e-9)
        world.lock_arm("right")
        world.execute("reach", joint_motion(kin, start, goal))
        world.step(0.5)
        assert np.array_equal(world.positions, start)  # commanded, but it stays where it is
        assert np.array_equal(kin.lower, lower) and np.array_equal(kin.upper, upper)  # nothing told to a model
        world.unlock_arm("right")
        world.execute("reach", joint_motion(kin, start, goal))
        world.step(3.0)
        assert np.allclose(world.positions[right], goal[right])
    finally:
        world.close()


def test_a_video_caption_says_what_just_failed_for_three_seconds_and_not_a_conditions_no() -> None:
    from types import SimpleNamespace

    from cutpour.running.report import TreeShape
    from cutpour.running.scenario_run import _Progress
    from cutpour.world.camera import Caption

    shape = TreeShape(types={"t": "sequence", "t/holding": "holding", "t/slice_down": "slice_down"},
                      labels={"t": "sequence", "t/holding": "holding", "t/slice_down": "slice_down"},
                      parent={"t/holding": "t", "t/slice_down": "t"},
                      children={"t": ("t/holding", "t/slice_down"), "t/holding": (), "t/slice_down": ()},
                      conditions=frozenset({"t/holding"}))
    world = SimpleNamespace(bead_counts={"cup1": 60, "cup2": 0}, cuts=[1, 2])
    trace: list[dict] = []
    progress, caption = _Progress(world, trace, shape), Caption()
    trace.append({"node": "t/holding", "status": "FAILURE", "message": "not held"})
    progress.caption(caption, 1.0)
    assert caption.alert == "" and caption.outcome == "slices 2   cup1 0% poured"
    trace += [{"node": "t/slice_down", "status": "FAILURE", "message": "the knife slipped"},
              {"node": "t", "status": "FAILURE", "message": ""}]
    world.bead_counts["cup1"] = 15
    progress.caption(caption, 2.0)
    assert caption.alert == "slice_down failed: the knife slipped" and "cup1 75% poured" in caption.outcome
    progress.caption(caption, 4.9)
    assert caption.alert
    progress.caption(caption, 5.1)
    assert caption.alert == ""


def test_beads_wider_than_their_container_are_stacked_on_its_axis() -> None:
    """A container's contents whose beads leave no room beside each other (a mutated object's:
    radius 2 cm in a 2.5 cm cup) are stacked one a layer, not looked for room for ever."""
    from cutpour.world.bodies import particles

    client = pybullet.connect(pybullet.DIRECT)
    try:
        beads = particles(client, np.array([0.0, 0.0, 0.0]), 0.025, 0.0, 5, 0.02)
        heights = sorted(pybullet.getBasePositionAndOrientation(b, physicsClientId=client)[0][2] for b in beads)
        assert len(beads) == 5 and all(b > a for a, b in zip(heights, heights[1:]))
    finally:
        pybullet.disconnect(client)
