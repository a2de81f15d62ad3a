"""Recording a run: camera frames of the scene, written as MP4 or GIF with imageio."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pybullet

from cutpour.errors import InputError

__all__ = ["Recorder", "frame"]

WIDTH, HEIGHT = 480, 360
FPS = 15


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
    """Frames at FPS of simulated time, from beside the robot looking at its work."""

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
        objects = [world.object_pose(n).translation for n in world.objects] or [world.base.translation]
        work = np.mean(objects, axis=0)
        self.target = work + np.array([0.0, 0.0, 0.05])
        # from across the worktop, a little to the side, looking back at the robot over the work
        away = work[:2] - world.base.translation[:2]
        away = away / (np.linalg.norm(away) or 1.0)
        side = np.array([-away[1], away[0]])
        self.eye = np.array([*(work[:2] + 0.75 * away + 0.45 * side), work[2] + 0.55])
        self.frames = 0

    def tick(self, now: float) -> None:
        if now + 1e-9 < self.next_time:
            return
        self.next_time += 1.0 / FPS
        self.writer.append_data(frame(self.world, self.eye, self.target))
        self.frames += 1

    def close(self) -> None:
        self.writer.close()
