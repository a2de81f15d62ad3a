"""Planners (``cutpour.planning``): what a leaf asks before it acts, worked out from what the
robot knows, with no PyBullet and no behaviour in them, so that each is tested on its own.

- :mod:`.pour_shape`: how far a container tips before its contents flow, and before it is
  empty, from its shape and what it holds;
- :mod:`.pour_feel`: what the wrist's force sensor says of a pour: the beads still held, the
  flow, the noise, filtered.

planning/ may import kinematics/ and the core, never nodes/ nor cutpour.world
(tests/test_layers.py); docs/architecture.md shows where it sits.
"""

__all__ = ["pour_feel", "pour_shape"]
