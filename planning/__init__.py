"""Planners (``cutpour.planning``): what a leaf asks before it acts, worked out from what the
robot believes, with no PyBullet and no behaviour in them, so that each is tested on its own.

- :mod:`.state`: the robot's beliefs a planner plans from (:class:`~.state.PlanningState`),
  its what-ifs (standing elsewhere, the torso at another height, an object moved), and a
  :class:`~.state.Snapshot` of senses written down (a scenario's: :func:`~.state.scenario_state`);
- :mod:`.arm`: the arm planner, its ways tried in order (straight in joint space, along the
  line, over the top, in from the side, a swing, a sampled path), and what a carried container
  may not do;
- :mod:`.scene`: what a motion may not pass through and which contacts it may make; the
  rehearsal of a plan with both arms where it puts them;
- :mod:`.standing`, :mod:`.take`: places to stand at a worktop, and where to take a thing from;
- :mod:`.reach`, :mod:`.grasps`, :mod:`.cut_geometry`, :mod:`.pour_geometry`, :mod:`.spots`,
  :mod:`.poses`: what an arm reaches, how a thing is taken, the poses of a cut and of a pour,
  spots to put a thing at;
- :mod:`.pour_shape`, :mod:`.pour_feel`: how far a container tips before its contents flow and
  before it is empty; what the wrist's force sensor says of a pour;
- :mod:`.record`: a planning state written down and read back to the same bits (a run's, for a
  test to plan from again).

planning/ may import kinematics/ and the core, never nodes/ nor cutpour.world
(tests/test_layers.py); docs/architecture.md shows where it sits.
"""

__all__ = ["state", "arm", "scene", "standing", "take", "reach", "grasps", "cut_geometry", "pour_geometry", "spots",
           "poses", "pour_shape", "pour_feel", "failure", "record"]
