"""Hollow containers as compounds of convex pieces, written as one Wavefront OBJ.

PyBullet keeps at most 16 shapes in a compound made with ``createCollisionShapeArray``, too
few for a round cup, let alone a bottle whose shoulder slopes to its neck (a flat shoulder
traps the beads in its corner at any tilt). A mesh file with one ``o`` part per piece, on the
other hand, becomes one convex hull per part and has no such limit, and the same file is the
body's visual, so what is seen is what collides.

Every piece is a hexahedron of eight corners: inner and outer radius, two angles, two heights
(a wall segment, a slice of the sloping shoulder, a neck segment); the bottom is a polygon
prism. The files are cached by their content in the temporary directory.
"""

from __future__ import annotations

import hashlib
import math
import os
import tempfile
from functools import lru_cache
from pathlib import Path

import numpy as np

from cutpour.geometry import floor_thickness_for
from cutpour.files.knowledge import Container
from cutpour.kinematics.reproducible import matmul, norm

__all__ = ["container_mesh", "container_pieces"]

BODY_SEGMENTS = 16
NECK_SEGMENTS = 8


def _hexahedron(r_in: tuple[float, float], r_out: tuple[float, float], angles: tuple[float, float],
                z: tuple[float, float]) -> np.ndarray:
    """Eight corners: index ``4 * outer + 2 * top + second_angle``; the radii are given at the
    bottom and the top (a shoulder narrows). Chords between the angles keep it convex."""
    corners = []
    for radii in (r_in, r_out):
        for top in (0, 1):
            for a in angles:
                r = radii[top]
                corners.append((r * math.cos(a), r * math.sin(a), z[top]))
    return np.array(corners)


_HEX_FACES = ((0, 1, 3, 2), (4, 6, 7, 5), (0, 4, 5, 1), (2, 3, 7, 6), (0, 2, 6, 4), (1, 5, 7, 3))


def container_pieces(container: Container) -> list[tuple[np.ndarray, tuple[tuple[int, ...], ...]]]:
    """The convex pieces (corners, faces) of a container in its own frame: origin at the centre
    of its bounding box, opening up."""
    c = container
    bottom = -c.total_height / 2
    floor = floor_thickness_for(c)
    shoulder = c.shoulder_height
    body_top = bottom + c.height - shoulder
    pieces = []
    n = BODY_SEGMENTS
    ring = [2 * math.pi * i / n for i in range(n + 1)]
    disc = np.array([(c.radius * math.cos(a), c.radius * math.sin(a), z) for z in (bottom, bottom + floor)
                     for a in ring[:-1]])
    pieces.append((disc, (tuple(range(n - 1, -1, -1)), tuple(range(n, 2 * n)),
                          *((i, (i + 1) % n, n + (i + 1) % n, n + i) for i in range(n)))))
    outer, inner = c.radius, c.radius - c.wall
    for a0, a1 in zip(ring, ring[1:]):
        pieces.append((_hexahedron((inner, inner), (outer, outer), (a0, a1), (bottom + floor * 0.5, body_top)),
                       _HEX_FACES))
    if c.neck is not None:
        n_out, n_in = c.neck.radius, c.neck.radius - c.wall
        top = bottom + c.height
        # the shoulder's shell is a wall thick across its slope
        across = c.wall / math.cos(math.atan2(outer - n_out, shoulder))
        for a0, a1 in zip(ring, ring[1:]):
            pieces.append((_hexahedron((outer - across, n_out - across), (outer, n_out), (a0, a1), (body_top, top)),
                           _HEX_FACES))
        neck_ring = [2 * math.pi * i / NECK_SEGMENTS for i in range(NECK_SEGMENTS + 1)]
        for a0, a1 in zip(neck_ring, neck_ring[1:]):
            pieces.append((_hexahedron((n_in, n_in), (n_out, n_out), (a0, a1), (top - c.wall, top + c.neck.height)),
                           _HEX_FACES))
    return pieces


def _obj_text(pieces) -> str:
    """OBJ text: one ``o`` part per piece, faces wound outwards with their normals."""
    lines, count, normals = ["# cutpour container: one convex part per piece"], 0, 0
    for k, (corners, faces) in enumerate(pieces):
        lines.append(f"o piece{k}")
        lines.extend(f"v {x:.6f} {y:.6f} {z:.6f}" for x, y, z in corners)
        centroid = corners.mean(axis=0)
        for face in faces:
            points = corners[list(face)]
            normal = np.cross(points[1] - points[0], points[2] - points[0])
            if norm(normal) < 1e-12:  # a degenerate first triangle: use the face's spread
                normal = np.cross(points[2] - points[0], points[-1] - points[0])
            if matmul(normal, points.mean(axis=0) - centroid) < 0:
                face, normal = face[::-1], -normal
            normal = normal / (norm(normal) or 1.0)
            normals += 1
            lines.append(f"vn {normal[0]:.6f} {normal[1]:.6f} {normal[2]:.6f}")
            lines.append("f " + " ".join(f"{count + i + 1}//{normals}" for i in face))
        count += len(corners)
    return "\n".join(lines) + "\n"


@lru_cache(maxsize=None)
def container_mesh(container: Container) -> str:
    """The path of the container's OBJ file (written once per distinct shape)."""
    text = _obj_text(container_pieces(container))
    digest = hashlib.sha1(text.encode()).hexdigest()[:16]
    folder = Path(tempfile.gettempdir()) / "cutpour-meshes"
    folder.mkdir(exist_ok=True)
    path = folder / f"container-{digest}.obj"
    if not path.exists():
        partial = folder / f".{digest}.{os.getpid()}.tmp"
        partial.write_text(text)
        os.replace(partial, path)  # atomic: concurrent runs never read half a file
    return str(path)
