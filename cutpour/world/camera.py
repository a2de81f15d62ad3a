"""Recording a run: camera frames of the scene with a caption, written as WebM (VP9), MP4 or GIF.

The camera stands on the robot's front side, above and to the right of the worktop it faces,
and looks down at its hands, so the counter hides neither the arms nor the objects; it moves
with the base. Frames come from PyBullet's EGL plugin (OpenGL, on Mesa's llvmpipe when there
is no GPU) when it loads, else from TinyRenderer; docs/video.md gives both costs.
"""

from __future__ import annotations

import contextlib
import os
import pkgutil
import sys
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pybullet

from cutpour.errors import InputError

from .quiet import quiet_c_output

__all__ = ["Recorder", "Renderer", "check_video_path", "VIDEO_SUFFIXES", "WIDTH", "HEIGHT", "FPS"]

WIDTH, HEIGHT = 1280, 720
FPS = 15  # frames per simulated second
FIELD_OF_VIEW_DEG = 50.0
#: The camera, in the base's frame (m): it looks at WORK_AHEAD_M in front of the base at
#: WORK_HEIGHT_M, from EYE_AHEAD_M in front, EYE_SIDE_M to its right, EYE_HEIGHT_M up: high
#: enough (about 50 degrees) to look down onto the worktop and into the cups rather than at
#: the worktop's edge.
WORK_AHEAD_M, WORK_HEIGHT_M = 0.45, 0.9
EYE_AHEAD_M, EYE_SIDE_M, EYE_HEIGHT_M = 1.25, 0.75, 2.35
#: Which renderer to use: "egl", "tiny", or unset for EGL when it loads.
RENDERER_ENV = "CUTPOUR_RENDERER"
CAPTION_HEIGHT_PX = 44

#: The PR2's links shaded as the robot is painted (by a word in the link's name, first match):
#: light grey shells, darker forearms, near-black wrists, grippers and sensors.
PR2_SHADES: tuple[tuple[tuple[str, ...], tuple[float, float, float, float]], ...] = (
    (("finger", "gripper", "palm", "wrist", "tool"), (0.18, 0.18, 0.2, 1.0)),
    (("head", "sensor", "laser", "camera", "projector", "kinect", "prosilica", "stereo"), (0.22, 0.22, 0.25, 1.0)),
    (("forearm", "elbow"), (0.55, 0.57, 0.6, 1.0)),
    (("shoulder", "upper_arm"), (0.86, 0.86, 0.88, 1.0)),
    (("wheel", "caster"), (0.15, 0.15, 0.15, 1.0)),
    (("torso", "base", ""), (0.9, 0.9, 0.91, 1.0)),
)

#: The video formats a run records, by file name suffix.
VIDEO_SUFFIXES = (".webm", ".mp4", ".gif")


def check_video_path(path: Path) -> None:
    """Refuse (InputError) a video file name of another format, before anything runs."""
    if Path(path).suffix.lower() not in VIDEO_SUFFIXES:
        raise InputError(f"--record {path}: expected a .webm, .mp4 or .gif file name")


class Renderer:
    """PyBullet's camera: the EGL plugin when it loads (it must load before the first body), else
    TinyRenderer. ``CUTPOUR_RENDERER=tiny`` or ``=egl`` chooses."""

    def __init__(self, wanted: str | None = None):
        self.wanted = (wanted or os.environ.get(RENDERER_ENV) or "").lower()
        if self.wanted not in ("", "egl", "tiny"):
            raise InputError(f"{RENDERER_ENV}={self.wanted}: expected egl or tiny")
        self.kind = "tiny"
        self.plugin = -1

    def attach(self, client: int) -> None:
        """Load the EGL plugin into a new client, before any body is made."""
        if self.wanted == "tiny":
            return
        loader = pkgutil.get_loader("eglRenderer")
        if loader is not None:
            with quiet_c_output():  # the plugin prints what OpenGL it found
                self.plugin = pybullet.loadPlugin(loader.get_filename(), "_eglRendererPlugin", physicsClientId=client)
        if self.plugin >= 0:
            self.kind = "egl"
        elif self.wanted == "egl":
            print(f"bt-run: warning: {RENDERER_ENV}=egl, but PyBullet's EGL plugin did not load (no libEGL?): "
                  "recording with TinyRenderer", file=sys.stderr)

    @property
    def flag(self) -> int:
        return pybullet.ER_BULLET_HARDWARE_OPENGL if self.kind == "egl" else pybullet.ER_TINY_RENDERER

    def frame(self, client: int, eye: np.ndarray, target: np.ndarray) -> np.ndarray:
        """One RGB image (HEIGHT x WIDTH x 3) from ``eye`` looking at ``target``."""
        view = pybullet.computeViewMatrix(eye.tolist(), target.tolist(), [0.0, 0.0, 1.0], physicsClientId=client)
        projection = pybullet.computeProjectionMatrixFOV(FIELD_OF_VIEW_DEG, WIDTH / HEIGHT, 0.05, 10.0,
                                                         physicsClientId=client)
        # no segmentation mask: reading it back costs a quarter of an EGL frame
        with quiet_c_output():  # the EGL plugin says its vendor on the first frames
            _, _, rgba, _, _ = pybullet.getCameraImage(WIDTH, HEIGHT, view, projection, renderer=self.flag,
                                                       flags=pybullet.ER_NO_SEGMENTATION_MASK, physicsClientId=client)
        return np.asarray(rgba, dtype=np.uint8).reshape(HEIGHT, WIDTH, 4)[:, :, :3]


def shade_pr2(client: int, body: int) -> None:
    """Colour every link of the PR2 by PR2_SHADES (TinyRenderer draws its meshes black)."""
    for link in range(-1, pybullet.getNumJoints(body, physicsClientId=client)):
        name = "base" if link < 0 else pybullet.getJointInfo(body, link, physicsClientId=client)[12].decode()
        colour = next(rgba for words, rgba in PR2_SHADES if any(w in name for w in words))
        pybullet.changeVisualShape(body, link, rgbaColor=list(colour), physicsClientId=client)


@dataclass
class Caption:
    """What a frame says: the running leaf, the simulated time, the outcome so far."""

    leaf: str = ""
    outcome: str = ""
    alert: str = ""  # what just failed, shown in red after the rest
    alert_until: float = -1.0

    def text(self, now: float) -> str:
        parts = [f"{now:6.1f} s", self.leaf or "-", self.outcome]
        return "   ".join(p for p in parts if p)


class Recorder:
    """Frames at FPS of simulated time, each with its caption, into a video file."""

    def __init__(self, world, path: Path, renderer: Renderer | None = None):
        path = Path(path)
        check_video_path(path)
        import imageio.v2 as imageio
        from PIL import ImageFont

        self.world = world
        self.path = path
        self.renderer = renderer or Renderer("tiny")
        self.caption = Caption()
        self.font = ImageFont.load_default(size=24)
        if world.robot is not None:
            shade_pr2(world.client, world.robot.body)
        path.parent.mkdir(parents=True, exist_ok=True)
        suffix = path.suffix.lower()
        if suffix == ".gif":
            self.writer = imageio.get_writer(path, mode="I", duration=1.0 / FPS, loop=0)
        elif suffix == ".mp4":
            self.writer = imageio.get_writer(path, fps=FPS, codec="libx264", quality=7, macro_block_size=8)
        else:  # VP9 in real-time mode: ffmpeg encodes on the other core while the run goes on
            self.writer = imageio.get_writer(path, fps=FPS, codec="libvpx-vp9", macro_block_size=8, ffmpeg_params=[
                "-deadline", "realtime", "-cpu-used", "8", "-row-mt", "1", "-b:v", "0", "-crf", "30"])
        self.next_time = 0.0
        self.frames = 0

    def view(self) -> tuple[np.ndarray, np.ndarray]:
        """Eye and target, in the world, from where the base stands now."""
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
        image = self.renderer.frame(self.world.client, *self.view())
        self.writer.append_data(self._captioned(image, self.caption.text(now), self.caption.alert))
        self.frames += 1

    def _captioned(self, image: np.ndarray, text: str, alert: str = "") -> np.ndarray:
        """The caption on a darkened band at the top of the frame, where a player's controls do
        not cover it (only the band is redrawn), and what just failed after it, in red, cut
        to what the frame's width holds."""
        from PIL import Image, ImageDraw

        band = Image.fromarray((image[:CAPTION_HEIGHT_PX] * 0.35).astype(np.uint8))
        draw = ImageDraw.Draw(band)
        draw.text((16, 9), text, font=self.font, fill=(255, 255, 255))
        if alert:
            left = 16 + self.font.getlength(text + "   ")
            while len(alert) > 4 and left + self.font.getlength(alert) > WIDTH - 16:
                alert = alert[:-4] + "\u2026"
            draw.text((left, 9), alert, font=self.font, fill=(255, 110, 95))
        image[:CAPTION_HEIGHT_PX] = np.asarray(band)
        return image

    def close(self) -> None:
        self.writer.close()
        if self.renderer.plugin >= 0 and self.world.client is not None:
            with quiet_c_output(), contextlib.suppress(pybullet.error):
                pybullet.unloadPlugin(self.renderer.plugin, physicsClientId=self.world.client)
