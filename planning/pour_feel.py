"""Pouring by feel: what the wrist's force sensor says of the beads a held source still holds,
and the decisions a tilt takes from it (is it flowing, has the flow stopped, is it enough).

The tilt reads the sensor once a tick. A reading (N) less the empty source's weight, over one
bead's weight, is a count of beads; a Kalman filter of that count and its rate keeps what the
noise hides and follows what the flow does. The source is weighed before it tips
(``baseline``): what it has lost since is what was poured.
Nothing here moves the arm; :class:`cutpour.nodes.pouring.Tilt` does, and asks.
"""

from __future__ import annotations

import bisect
import math
from collections.abc import Callable

import numpy as np

from cutpour.robot_interface import GRAVITY_M_S2, WRIST_FORCE_RESOLUTION_N
from cutpour.kinematics.reproducible import matmul

__all__ = ["GRAVITY_M_S2", "WristScale", "PourFeel", "FLOW_CHANGE_BEADS_S2", "FLOW_FELT_BEADS",
           "FLOW_FELT_NOISE", "STILL_BEADS", "EMPTY_BEADS", "STOP_MARGIN_BEADS", "FLOW_WINDOW_S",
           "RECENT_FLOWS"]

#: How fast a flow may change (beads/s^2, the filter's process noise): from nothing to 30
#: beads a second in a fifth of a second. Larger follows a flow's start sooner and keeps more
#: of a noisy sensor's noise.
FLOW_CHANGE_BEADS_S2 = 150.0
#: How many beads the source must have lost since the last mark to feel that it flows (beads),
#: at least, and in the level's own uncertainty (five times that of a difference of two: no
#: noisy reading over a pour starts a flow).
FLOW_FELT_BEADS = 1.0
FLOW_FELT_NOISE = 5.0
#: How little the level may change over the settle time for the flow to have stopped (beads).
STILL_BEADS = 0.75
#: A source that feels no heavier than this many beads over its own weight is empty (beads).
EMPTY_BEADS = 0.5
#: How near the asked amount (poured and still to come) is near enough to tilt back (beads).
STOP_MARGIN_BEADS = 0.3
#: Over how long the flow's rate is taken for what will still come out (s): beads leave in
#: ones and twos, and a tick's step of two (60 beads/s at 30 Hz) is not the flow.
FLOW_WINDOW_S = 0.3
#: How many of a pour's last flows, after its first, tell what one more will bring: beads on
#: a wall tipped past their repose leave in bursts (two or three from a cup, the first one,
#: the heap's own, bigger), and what is still rolling when the tilt ends comes too.
RECENT_FLOWS = 3


class WristScale:
    """The beads a held source holds, as its wrist feels them: ``read`` (N) once a tick, less
    the empty source's weight (``empty_kg``), over a bead's (``bead_kg``). Once calibrated (the
    source weighed still), a Kalman filter of the beads held and their rate of change follows
    the readings: with a precise sensor it follows each one; with a noisy one it averages as
    much as the noise asks and the flow's changes allow."""

    def __init__(self, read: Callable[[], float], clock: Callable[[], float], empty_kg: float, bead_kg: float):
        self.read, self.clock = read, clock
        self.empty_n, self.bead_n = empty_kg * GRAVITY_M_S2, bead_kg * GRAVITY_M_S2
        self.times: list[float] = []
        self.beads: list[float] = []
        # the least noise a reading has (beads): the sensor's resolution as a uniform error
        self.least_noise = WRIST_FORCE_RESOLUTION_N / self.bead_n / math.sqrt(12.0)
        self.noise = self.least_noise  # beads: the readings' spread while nothing flowed
        self._x: np.ndarray | None = None  # the filter's beads held and rate (beads, beads/s)
        self._levels: list[tuple[float, float]] = []  # (time, the filter's beads held) since calibrated
        self._p = np.eye(2)

    def sample(self) -> None:
        """One reading, now (a second one in the same instant replaces the first)."""
        now, beads = self.clock(), (self.read() - self.empty_n) / self.bead_n
        if self.times and abs(self.times[-1] - now) < 1e-9:
            self.beads[-1] = beads
            return
        dt = now - self.times[-1] if self.times else 0.0
        self.times.append(now)
        self.beads.append(beads)
        if self._x is not None:
            self._filter(beads, dt)
            self._levels.append((now, float(self._x[0])))

    def _filter(self, z: float, dt: float) -> None:
        f = np.array([[1.0, dt], [0.0, 1.0]])
        g = np.array([[dt * dt / 2.0], [dt]])
        x = matmul(f, self._x)
        p = matmul(matmul(f, self._p), f.T) + FLOW_CHANGE_BEADS_S2 ** 2 * matmul(g, g.T)
        s = p[0, 0] + self.noise ** 2
        k = p[:, 0] / s
        self._x = x + k * (z - x[0])
        self._p = p - np.outer(k, p[0, :])

    def calibrate(self, since: float) -> float:
        """The beads held, from the readings since ``since`` (simulated s), while nothing flowed:
        their mean; their spread is the sensor's noise, and the filter starts from them."""
        t, b = np.array(self.times), np.array(self.beads)
        still = b[t >= since - 1e-9]
        if not len(still):
            still = b[-1:]
        spread = float(still.std(ddof=1)) if len(still) > 2 else 0.0
        self.noise = max(self.least_noise, spread)
        held = float(still.mean())
        self._x = np.array([held, 0.0])
        self._p = np.diag([self.noise ** 2 / len(still), 1.0])
        self._levels = [(self.times[-1], held)]
        return held

    @property
    def level_noise(self) -> float:
        """The uncertainty of the level (beads, one standard deviation)."""
        return math.sqrt(max(self._p[0, 0], 0.0)) if self._x is not None else self.noise

    def period(self) -> float:
        """The time between the last two readings (s): a tick."""
        return self.times[-1] - self.times[-2] if len(self.times) > 1 else 0.0

    def outflow(self, seconds: float) -> float:
        """How fast the beads held fell over the last ``seconds`` (beads/s, the filter's levels;
        over as long as there are, when fewer; 0 before the filter starts)."""
        if len(self._levels) < 2:
            return 0.0
        now, last = self._levels[-1]
        # the first level within the window (called every tick: a search, not a scan)
        then, before = self._levels[bisect.bisect_left(self._levels, now - seconds - 1e-9, key=lambda level: level[0])]
        return (before - last) / (now - then) if now > then else 0.0

    def level(self) -> float:
        """The beads held now (the last reading, before the filter starts)."""
        if self._x is not None:
            return float(self._x[0])
        return float(self.beads[-1]) if self.beads else float("nan")

    def still_change(self, seconds: float) -> float | None:
        """How much the beads held fell over the last ``seconds`` (the means of its first and
        second halves), None before there are readings over that long."""
        t, b = np.array(self.times), np.array(self.beads)
        if not len(t) or t[-1] - t[0] < seconds - 1e-9:
            return None
        keep = t > t[-1] - seconds - 1e-9
        t, b = t[keep], b[keep]
        first = t < t[-1] - seconds / 2
        if not np.any(first) or np.all(first):
            return None
        return float(b[first].mean() - b[~first].mean())


class PourFeel:
    """The decisions of a pour by feel, from a :class:`WristScale`: the source weighed before it
    tips (:meth:`weigh`), whether it flows (the beads held down FLOW_FELT_BEADS from the last
    :meth:`mark`), whether the flow has stopped (less than STILL_BEADS over ``settle_s``),
    whether it is empty, and whether what was poured, with what will still come out while it
    tilts back (the rate times ``tail_s``), is the ``asked`` count (None: all of it)."""

    def __init__(self, scale: WristScale, asked: float | None, settle_s: float):
        self.scale, self.asked, self.settle_s = scale, asked, settle_s
        self.baseline: float | None = None
        self.marked: float | None = None
        self.holding_since: float | None = None
        self.flows: list[float] = []  # what each flow brought, from its mark to its end (beads)

    def weigh(self, since: float) -> float:
        """The beads the source held before it tipped: from the readings since ``since``."""
        self.baseline = self.scale.calibrate(since)
        self.marked = self.baseline
        return self.baseline

    def mark(self) -> None:
        """From here, a flow is felt when FLOW_FELT_BEADS more have gone."""
        self.marked = self.scale.level()

    def poured(self) -> float:
        """The beads the source has lost since it was weighed."""
        return 0.0 if self.baseline is None else self.baseline - self.scale.level()

    def flowing(self) -> bool:
        felt = max(FLOW_FELT_BEADS, FLOW_FELT_NOISE * math.sqrt(2.0) * self.scale.level_noise)
        return self.marked is not None and self.marked - self.scale.level() >= felt

    def empty(self) -> bool:
        return self.scale.level() <= EMPTY_BEADS

    def hold(self) -> None:
        """A hold begins now: the flow may be called stopped after ``settle_s``."""
        self.holding_since = self.scale.clock()

    def stopped(self) -> bool:
        """No more than STILL_BEADS lost over the last ``settle_s`` of a hold."""
        now = self.scale.clock()
        if self.holding_since is None or now - self.holding_since < self.settle_s - 1e-9:
            return False
        fell = self.scale.still_change(self.settle_s)
        return fell is not None and fell < STILL_BEADS / 2

    def flow_ended(self) -> None:
        """A flow has ended (held until it stopped): what it brought since the last mark, when
        that is a flow's worth (a bead rocking over the rim as the source turns is felt as one
        for a moment, and brings nothing: less than half a bead)."""
        brought = self.marked - self.scale.level() if self.marked is not None else 0.0
        if brought > FLOW_FELT_BEADS / 2:
            self.flows.append(brought)

    def close_enough(self) -> bool:
        """Whether stopping now, short by what is left of the asked count, is no further off
        than one more flow would be, on average over the last RECENT_FLOWS after the first
        (a flow's burst, once begun, comes whole: the tilt cannot cut it short)."""
        recent = self.flows[1:][-RECENT_FLOWS:]
        if self.asked is None or not recent:
            return False
        left = self.asked - self.poured()
        return left <= sum(abs(flow - left) for flow in recent) / len(recent)

    def enough(self, tail_s: float) -> bool:
        """Whether the beads poured, and those the flow (over FLOW_WINDOW_S) will still bring
        out in ``tail_s``, make the asked count (never, when all is asked)."""
        if self.asked is None:
            return False
        coming = max(0.0, self.scale.outflow(FLOW_WINDOW_S)) * tail_s
        return self.poured() + coming >= self.asked - STOP_MARGIN_BEADS
