"""Object knowledge (objects/*.yaml): what an object is, how it is shaped, what it affords.

The format (README.md's "Writing an object"; the layers: docs/architecture.md): a type, a
shape (box, cylinder, container, mesh), mass and colour, affordance words, and per affordance
what the tasks need (the cut's tool and slice thickness, a tool's grip and working edge, a
container's contents). Poses are optional overrides; the world derives them from the shape
when absent.
"""

from __future__ import annotations

from importlib import resources
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import Field, model_validator

from cutpour.files.diagnostics import InputErrors
from cutpour.files.modelcheck import Name, Strict, check_file

__all__ = [
    "AFFORDANCES", "POSE_NAMES", "Pose", "Shape", "Cylinder", "Container", "Neck", "Mesh", "CutKnowledge",
    "ToolKnowledge",
    "Contents", "PourKnowledge", "ObjectKnowledge", "builtin_objects_dir", "load_object", "check_object_file",
]

#: The poses a task reads from object knowledge (each derived from the shape when absent).
POSE_NAMES = ("hold", "slice_up", "slice_down", "tilt_approach")
#: The affordance words of the deliverable's tables (seed 004).
AFFORDANCES = ("cut", "cut_with", "hold", "pick_up", "pour_from", "pour_into", "stir", "stir_with", "drop_into")

Positive = Annotated[float, Field(gt=0)]
Vec3 = tuple[float, float, float]


def builtin_objects_dir() -> Path:
    """The object knowledge shipped with cutpour (package data)."""
    return Path(str(resources.files("cutpour.objects")))


class Pose(Strict):
    """A pose in the object's frame: position (m) and roll-pitch-yaw (degrees)."""

    xyz: Vec3 = (0.0, 0.0, 0.0)
    rpy_deg: Vec3 = (0.0, 0.0, 0.0)


class Cylinder(Strict):
    radius: Positive
    length: Positive
    axis: Literal["x", "y", "z"] = "z"


class Neck(Strict):
    """A bottle's neck (outer radius and height above the body, m) and the height of the
    shoulder that slopes from the body to it (default: as high as it narrows, 45 degrees)."""

    radius: Positive
    height: Positive
    shoulder: Positive | None = None


class Container(Strict):
    """An open-topped cup (radius, height and wall thickness, m); a bottle has a neck."""

    radius: Positive
    height: Positive
    wall: Positive
    neck: Neck | None = None

    @model_validator(mode="after")
    def _walls_fit(self) -> "Container":
        if self.wall >= self.radius:
            raise ValueError(f"the wall ({self.wall} m) must be thinner than the radius ({self.radius} m)")
        if self.neck is not None and self.neck.radius > self.radius:
            raise ValueError("the neck cannot be wider than the body")
        if self.neck is not None and self.neck.radius <= self.wall:
            raise ValueError(f"the neck ({self.neck.radius} m) must be wider than the wall ({self.wall} m)")
        if self.neck is not None and self.neck.shoulder is not None and self.neck.shoulder >= self.height:
            raise ValueError(f"the shoulder ({self.neck.shoulder} m) must be lower than the body ({self.height} m)")
        return self

    @property
    def total_height(self) -> float:
        """Body and neck (m)."""
        return self.height + (self.neck.height if self.neck else 0.0)

    @property
    def shoulder_height(self) -> float:
        """The height of a bottle's sloping shoulder (0 for a cup): its knowledge's, else as
        high as it narrows (45 degrees)."""
        if self.neck is None:
            return 0.0
        return self.neck.shoulder if self.neck.shoulder is not None else self.radius - self.neck.radius


class Mesh(Strict):
    file: str
    scale: Positive | tuple[Positive, Positive, Positive] = 1.0


class Shape(Strict):
    """Exactly one of ``box`` (its x, y, z extents in m), ``cylinder``, ``container``, ``mesh``."""

    box: tuple[Positive, Positive, Positive] | None = None
    cylinder: Cylinder | None = None
    container: Container | None = None
    mesh: Mesh | None = None

    @model_validator(mode="after")
    def _exactly_one(self) -> "Shape":
        given = [k for k in ("box", "cylinder", "container", "mesh") if getattr(self, k) is not None]
        if len(given) != 1:
            raise ValueError(f"a shape is exactly one of box, cylinder, container, mesh; found {given or 'none'}")
        if self.mesh is not None:  # the world builds boxes, cylinders and containers only
            raise ValueError("mesh shapes are not supported yet: describe the object as a box, a cylinder or a "
                             "container (its bounding box is what the tasks use)")
        return self

    @property
    def kind(self) -> str:
        return next(k for k in ("box", "cylinder", "container", "mesh") if getattr(self, k) is not None)

    def half_extents(self) -> tuple[float, float, float]:
        """Half the extents of the shape's bounding box in the object's frame (m)."""
        if self.box is not None:
            return (self.box[0] / 2, self.box[1] / 2, self.box[2] / 2)
        if self.cylinder is not None:
            c = self.cylinder
            half = [c.radius, c.radius, c.radius]
            half["xyz".index(c.axis)] = c.length / 2
            return (half[0], half[1], half[2])
        c = self.container
        return (c.radius, c.radius, c.total_height / 2)

    @property
    def round_footprint(self) -> float | None:
        """The radius of the shape's footprint when it stands on a round base (a container, an
        upright cylinder), else None (a box's footprint is its rectangle)."""
        if self.container is not None:
            return self.container.radius
        if self.cylinder is not None and self.cylinder.axis == "z":
            return self.cylinder.radius
        return None


class CutKnowledge(Strict):
    """How the object is cut: with which tool, how thick the slices, how many slices stay
    uncut at the end (the part the holding gripper keeps; the thesis keeps 3)."""

    tool: Name
    thickness: Annotated[float, Field(gt=0, le=0.5)]
    skip_last: Annotated[int, Field(ge=0)] = 3


class ToolKnowledge(Strict):
    """Where a tool is held (``grip``) and where it works (``edge``), in the tool's frame.

    The gripper takes ``grip`` from above, its fingers closing across the tool's narrower
    horizontal side. The ``edge`` frame follows one convention for every knife: its origin
    on the middle of the cutting edge, y along the blade towards the handle, z from the
    edge to the spine, x normal to the blade; cutting puts that frame upright across the
    food, so a knife lying flat (``knife``) is turned on its side and one standing on its
    spine (``big_knife``) is not.
    """

    grip: Pose
    edge: Pose
    pregrasp_height: Positive = 0.20


class Contents(Strict):
    """What a container holds: so many particles of this radius (m), each of this mass (kg):
    what the wrist feels of them."""

    particles: Annotated[int, Field(ge=0, le=2000)]
    radius: Annotated[float, Field(gt=0, le=0.05)]
    mass: Annotated[float, Field(gt=0, le=1.0)] = 0.002


class PourKnowledge(Strict):
    """Overrides of what the shape says of a pour (planning/pour_shape.py): the tilt at which the
    contents reach the lip (``angle_deg``) and the tilt past which nothing stays inside
    (``max_angle_deg``), degrees."""

    angle_deg: Annotated[float, Field(gt=0, le=180)] | None = None
    max_angle_deg: Annotated[float, Field(gt=0, le=180)] | None = None

    @model_validator(mode="after")
    def _ordered(self) -> "PourKnowledge":
        if self.angle_deg is not None and self.max_angle_deg is not None and self.max_angle_deg < self.angle_deg:
            raise ValueError(f"max_angle_deg ({self.max_angle_deg}) is below angle_deg ({self.angle_deg})")
        return self


class ObjectKnowledge(Strict):
    """One objects/*.yaml file."""

    type: Name
    doc: str = ""
    shape: Shape
    mass: Positive
    color: tuple[float, float, float, float] = (0.6, 0.6, 0.6, 1.0)
    affordances: list[Literal[AFFORDANCES]] = []  # type: ignore[valid-type]
    cut: CutKnowledge | None = None
    tool: ToolKnowledge | None = None
    contents: Contents | None = None
    pour: PourKnowledge | None = None
    poses: dict[Literal[POSE_NAMES], Pose] = {}  # type: ignore[valid-type]

    @model_validator(mode="after")
    def _knowledge_matches_affordances(self) -> "ObjectKnowledge":
        if any(not 0.0 <= c <= 1.0 for c in self.color):
            raise ValueError("color components are between 0 and 1 (red, green, blue, alpha)")
        if "cut" in self.affordances and self.cut is None:
            raise ValueError("an object with the cut affordance needs `cut: {tool, thickness}`")
        if self.cut is not None and "cut" not in self.affordances:
            raise ValueError("`cut:` is given but `cut` is not among the affordances")
        if "cut_with" in self.affordances and self.tool is None:
            raise ValueError("a tool (cut_with) needs `tool: {grip, edge}`")
        if ("pour_from" in self.affordances or "pour_into" in self.affordances) and self.shape.container is None:
            raise ValueError("pouring from or into an object needs a container shape")
        if len(set(self.affordances)) != len(self.affordances):
            raise ValueError("an affordance is listed twice")
        approach = self.poses.get("tilt_approach")
        if approach is not None and "pour_from" not in self.affordances:
            raise ValueError("a tilt_approach pose is for a source to pour from (add pour_from to the affordances)")
        if approach is not None and any(approach.rpy_deg):
            raise ValueError("the tilt_approach pose is a position (the lip from the target's rim centre: "
                             "x towards the target, z up); leave out rpy_deg")
        return self


def check_object_file(path: Path, display: str | None = None) -> tuple[ObjectKnowledge | None, Any, list]:
    """An object file checked on its own: (the knowledge or None, the YAML document, the
    problems). The type must be the file's name: that is how scenarios find it."""
    from cutpour.files.diagnostics import Diagnostic, Location
    from cutpour.files.yamlsource import location_of

    display = display or str(path)
    model, data, problems = check_file(ObjectKnowledge, path, display)
    if data is None:
        return None, None, problems
    if model is not None and model.type != path.stem:
        problems.append(Diagnostic(location_of(data, "type") or Location(display, 1, 1),
                                   f"the object type {model.type!r} must match the file name", expected=path.stem))
        model = None
    return model, data, problems


def load_object(path: Path, display: str | None = None) -> ObjectKnowledge:
    """An object file, checked (raises :class:`~cutpour.files.diagnostics.InputErrors`)."""
    model, _, errors = check_object_file(path, display)
    if errors:
        raise InputErrors(errors)
    assert model is not None  # no errors means a model
    return model
