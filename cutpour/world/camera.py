"""Recording a run: camera frames of the scene, written as MP4 or GIF with imageio."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pybullet

from cutpour.errors import InputError

__all__ = ["Recorder", "frame"]

WIDTH, HEIGHT = 480, 360
FPS = 15
#: The camera, in the base's frame (m): it looks at WORK_AHEAD_M in front of the base at
#: WORK_HEIGHT_M, from EYE_AHEAD_M in front, EYE_SIDE_M to its right, EYE_HEIGHT_M up.
WORK_AHEAD_M, WORK_HEIGHT_M = 0.55, 0.85
EYE_AHEAD_M, EYE_SIDE_M, EYE_HEIGHT_M = 1.9, 0.7, 1.75


def frame(world, eye: np.ndarray, target: np.ndarray) -> np.ndarray:
    """One RGB image (HEIGHT x WIDTH x 3) from ``eye`` looking at ``target``."""
    view = pybullet.computeViewMatrix(eye.tolist(), target.tolist(), [0.0, 0.0, 1.0], physicsClientId=world.client)
    projection = pybullet.computeProjectionMatrixFOV(55.0, WIDTH / HEIGHT, 0.05, 10.0, physicsClientId=world.client)
    _, _, rgba, _, _ = pybullet.getCameraImage(WIDTH, HEIGHT, view, projection,
                                               renderer=pybullet.ER_TINY_RENDERER, physicsClientId=world.client)
    return np.asarray(rgba, dtype=np.uint8).reshape(HEIGHT, WIDTH, 4)[:, :, :3]


#: The video formats a run records, by file name suffix.
VIDEO_SUFFIXES = (".mp4", ".gif")


def check_video_path(path: Path) -> None:
    """Refuse (InputError) a video file name of another format, before anything runs."""
    if Path(path).suffix.lower() not in VIDEO_SUFFIXES:
        raise InputError(f"--record {path}: expected a .mp4 or .gif file name")


class Recorder:
    """Frames at FPS of simulated time, from the robot's front side looking at its work."""

    def __init__(self, world, path: Path):
        path = Path(path)
        check_video_path(path)
        import imageio.v2 as imageio

        self.world = world
        self.path = path
        path.parent.mkdir(parents=True, exist_ok=True)
        if path.suffix.lower() == ".gif":
            self.writer = imageio.get_writer(path, mode="I", duration=1.0 / FPS, loop=0)
        else:
            self.writer = imageio.get_writer(path, fps=FPS, codec="libx264", quality=7, macro_block_size=8)
        self.next_time = 0.0
        self.frames = 0

    def view(self) -> tuple[np.ndarray, np.ndarray]:
        """Eye and target: from the robot's front side (across the worktop it faces), a little
        to its right and above, looking down at its hands; it follows the base as it drives."""
        base = self.world.base
        ahead, left = base.rotation[:, 0], base.rotation[:, 1]
        origin = base.translation
        target = origin + WORK_AHEAD_M * ahead + np.array([0.0, 0.0, WORK_HEIGHT_M])
        eye = origin + EYE_AHEAD_M * ahead - EYE_SIDE_M * left + np.array([0.0, 0.0, EYE_HEIGHT_M])
        return eye, target

    def tick(self, now: float) -> None:
        if now + 1e-9 < self.next_time:
            return
        self.next_time += 1.0 / FPS
        self.writer.append_data(frame(self.world, *self.view()))
        self.frames += 1

    def close(self) -> None:
        self.writer.close()
