"""The steps of a pour by feel, each a segment that what the wrist feels chooses: once the source
is weighed, tip on slowly until beads flow; when they flow, ease back (for a part of it) and
hold while they do; when the flow stops with beads left, back at speed to a little short of
where they last flowed, and creep on again; end once the amount asked is (as good as) out, the
source feels empty or it is tipped as far as its shape allows (planning/pour_feel.py reads
the wrist). ``tilt`` (nodes/pouring.py) weighs the source and tips it fast to where this
begins; a step's decisions are made in the tick its segment ends, as the wrist's feel requires.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from cutpour.kinematics import JointTrajectory
from cutpour.planning.failure import NodeFailure
from cutpour.planning.pour_feel import EMPTY_BEADS, PourFeel, WristScale
from cutpour.planning.pour_geometry import POURING, TURNING, tilted
from cutpour.plans import Amount

from .motion import MotionLeaf
from .segments import Segment

__all__ = ["PourByFeel", "FEEL_LEAD_DEG", "WEIGH_S", "still"]

#: How far short of where the shape says the flow begins a tilt goes at its speed (deg); from
#: there on it tips slowly, at FEELING's speed, until the wrist feels beads go.
FEEL_LEAD_DEG = 15.0
FEELING = {"angular_speed": math.radians(12.0), "linear_speed": 0.05, "max_angular_step_rad": math.radians(2.0)}
FEELING_NEAR = {**FEELING, "angular_speed": math.radians(5.0)}
#: How far short of where beads last flowed a tilt that tips further returns to at its speed,
#: before it creeps on (deg).
RETURN_SHORT_DEG = 3.0
#: How long beads still leave at the rate they flowed once a tilt ends, besides the next tick
#: (s): those rolling on the wall near the lip while `tilt_back` turns it back up (measured over
#: 23 part pours at the sink area, seed 12 of a sweep of its own: 80 ms left them 0.8 beads
#: short on average).
STOP_TAIL_S = 0.05
#: Fewer than this many beads still to go of an amount, the tilt creeps on at FEELING_NEAR's
#: speed and backs off EASE_BACK_NEAR_DEG when they flow: what rolls out at once is less.
NEAR_BEADS = 20.0
EASE_BACK_NEAR_DEG = 12.0
#: How far a tilt backs off when it feels the flow begin (deg).
EASE_BACK_DEG = 8.0
#: When the arm cannot tip the source as far as its shape allows, how much less is tried at a time (deg).
FEEL_STEP_BACK_DEG = 5.0
#: How long the source is held still to weigh it before it tips (s): ten readings.
WEIGH_S = 0.3


def still(robot: Any, positions: np.ndarray, seconds: float) -> Any:
    """Holding still for ``seconds`` (a trajectory that does not move)."""
    if seconds <= 0:
        return None
    return JointTrajectory(robot.joint_names, np.array([0.0, seconds]), np.array([positions, positions]))



class PourByFeel(MotionLeaf):
    """The steps of a pour by feel (see the module), for a leaf that has weighed its source
    (``_scale``), knows where it stands (``_arm``, ``_frame``, ``_direction``, ``_source``,
    ``_most_deg``, ``_began_at``) and how far it is tipped (:meth:`tipped_deg`)."""

    TIPS_CONTENTS = True
    THINKS_WITHIN_A_TICK = True  # its decisions are made in the tick its segment ends, as its feel requires
    # set as it starts (segments): none of them before it first has
    _feel: PourFeel | None = None
    _scale: WristScale | None = None

    def tipped_deg(self) -> float:
        raise NotImplementedError

    def _weighed(self) -> None:
        """Tipped short of the flow: weigh what it holds (what was read since the tilt began),
        then tip on slowly until it flows."""
        amount = Amount.of(self.value("amount"))
        self._feel = PourFeel(self._scale, None, float(self.value("settle")))
        held = self._feel.weigh(self._began_at)
        asked = None  # all that will come out: the tilt goes on while it flows
        if amount.particles is not None:
            asked = float(amount.particles) if amount.particles < held - EMPTY_BEADS else None
        elif not amount.all:
            asked = amount.beads_of(max(held, 0.0))
        self._feel.asked = asked
        self.trace_data = {**(self.trace_data or {}), "source": self._source.name, "target": self.value("pour").target,
                           "asked": self.value("amount"), "felt_beads": round(held, 1),
                           "asked_beads": None if asked is None else round(asked, 1)}
        self._then(self._tip_until_it_flows("tip until it flows"))

    def _about_lip(self, deg: float, what: str, speeds: dict, until: Any = None, then: Any = None) -> Segment:
        """``deg`` further (or back, negative) about the lip from where the source is now, as a
        straight line at ``speeds``; where no such line exists, nothing to move (held where it is)."""
        line = self.line_to(self._arm, self._frame, tilted(self.frame_pose(self._frame), self._direction,
                                                           math.radians(deg)), what, **speeds)

        def plan(positions: np.ndarray) -> Any:
            try:
                return line.plan(positions)
            except NodeFailure:
                return None

        return Segment(what, plan, then=then, until=until)

    def _then(self, segment: Segment | None) -> None:
        if segment is not None:
            self.queue.insert(0, segment)

    def _tip_until_it_flows(self, what: str) -> Segment | None:
        """Slowly on about the lip towards the most the shape allows, until the wrist feels beads
        go; None when it is there already, or when it feels empty."""
        feel = self._feel
        if feel.empty() or self.tipped_deg() >= self._most_deg - 0.5:
            self._stop_tipping("as far as its shape lets it" if not feel.empty() else "")
            return None
        feel.mark()
        arm, frame, direction = self._arm, self._frame, self._direction

        def plan(positions: np.ndarray) -> Any:
            here = self.state.frame_pose(frame, positions)
            now = self.tipped_deg()
            reason = ""
            # as far as the arm tips it: the most first, then a little less at a time
            for most in np.arange(self._most_deg, now + 0.5, -FEEL_STEP_BACK_DEG):
                line = self.line_to(arm, frame, tilted(here, direction, math.radians(most - now)), what,
                                    **(FEELING_NEAR if self._near() else FEELING))
                try:
                    return line.plan(positions)
                except NodeFailure as failure:
                    reason = str(failure)
            self._stop_tipping(f"no further: {reason}" if reason else "")
            return None

        return Segment(what, plan, then=self._tipped, until=lambda: feel.flowing() or self._enough())

    def _tipped(self) -> None:
        """The slow tip ended: beads flow (hold it there), or it went as far as it could."""
        if self._enough():
            return
        if self._feel.flowing():
            if self._flowed_at_deg is None:
                self._flowed_at_deg = self.tipped_deg()
            self._last_flowed_deg = self.tipped_deg()
            # beads on a wall that slopes past their repose roll out all at once: for a part of
            # them, back a little so that they come as a trickle, then hold while they do
            self._then(self._ease_back() if self._feel.asked is not None else self._hold())
        elif self.tipped_deg() >= self._most_deg - 0.5:
            self._stop_tipping("as far as its shape lets it")

    def _ease_back(self) -> Segment:
        """Back EASE_BACK_DEG about the lip, fast, then hold."""
        back = EASE_BACK_NEAR_DEG if self._near() else EASE_BACK_DEG
        return self._about_lip(-back, "ease back", TURNING, until=self._enough,
                               then=lambda: None if self._enough() else self._then(self._hold()))

    def _hold(self) -> Segment:
        """Hold still while beads flow: until the flow stops, the source feels empty, or the asked
        amount is (as good as) poured."""
        feel = self._feel
        feel.hold()

        def plan(positions: np.ndarray) -> Any:
            return still(self.robot, positions, float(self.value("hold")))

        def until() -> bool:
            return feel.empty() or feel.stopped() or self._enough()

        return Segment("let it flow", plan, then=self._after_hold, until=until)

    def _after_hold(self) -> None:
        feel = self._feel
        if self._enough() or feel.empty():
            return
        feel.flow_ended()
        if feel.close_enough():
            return
        # the flow stopped with beads left (or kept on past the longest hold): tip further,
        # back at its speed to a little short of where they last flowed, then creeping
        self._then(self._tip_until_it_flows("tip further"))
        last = self._last_flowed_deg
        if last is not None and self.tipped_deg() < last - 2 * RETURN_SHORT_DEG:
            self._then(self._about_lip(last - RETURN_SHORT_DEG - self.tipped_deg(), "back to where it flowed",
                                       POURING, until=self._feel.flowing))

    def _near(self) -> bool:
        """Whether fewer than NEAR_BEADS are still to go of an amount asked."""
        feel = self._feel
        return feel is not None and feel.asked is not None and feel.asked - feel.poured() < NEAR_BEADS

    def _enough(self) -> bool:
        """Whether what has been poured, and what will still come out, make the amount asked."""
        return self._feel.enough(self._tail_s())

    def _tail_s(self) -> float:
        """How long beads still come out at the rate they flow once the tilt is to end: the next
        tick, and STOP_TAIL_S while `tilt_back` brings the wall they roll on back up."""
        return self._scale.period() + STOP_TAIL_S

    def _stop_tipping(self, why: str) -> None:
        if why:
            self.memory.tip_stopped.setdefault(self._arm, f"tipped {self.tipped_deg():.0f} deg, {why}")
