"""The world on its own: building a scene, grasp checks, cutting, and recorded frames."""

from __future__ import annotations

from pathlib import Path

import imageio.v2 as imageio
import numpy as np

from cutpour.scenario import load_scenario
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


def test_the_recorder_draws_the_scene(tmp_path: Path) -> None:
    world = _world(show_robot=True)
    try:
        recorder = Recorder(world, tmp_path / "clip.mp4")
        for tick in range(3):
            recorder.tick(tick / 15)
        recorder.close()
    finally:
        world.close()
    reader = imageio.get_reader(tmp_path / "clip.mp4")
    assert reader.count_frames() == 3 and recorder.frames == 3
    image = np.asarray(reader.get_data(0))
    assert image.shape[:2] == (360, 480) and image.std() > 10  # not a blank frame
