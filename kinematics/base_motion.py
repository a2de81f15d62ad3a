"""The PR2's base as a planar pose (x, y, yaw) that drives: timed paths within speed and
acceleration limits.

The PR2's base is omnidirectional (four powered casters): it translates in any direction and
turns on the spot. A :class:`BasePath` goes through its waypoints in turn, each leg a straight
line in x, y and yaw, every leg starting and ending at rest, with a trapezoidal speed profile:
no axis faster than :data:`PR2_BASE_LIMITS` allows, no faster change of speed than its
acceleration limits (gentle enough that a full cup carried by the robot does not slosh over).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pinocchio as pin

__all__ = ["BaseLimits", "BasePath", "PR2_BASE_LIMITS", "base_path", "base_placement", "wrap_angle"]


@dataclass(frozen=True)
class BaseLimits:
    """Speed (m/s, rad/s) and acceleration (m/s², rad/s²) limits of a planar base."""

    speed_m_s: float
    turn_rad_s: float
    accel_m_s2: float
    turn_accel_rad_s2: float


#: The PR2's base: 0.5 m/s and 1 rad/s (its manual's nominal top speeds), accelerations of
#: 0.25 m/s² and 0.5 rad/s² (a quarter of what its casters do: a carried cup stays calm).
PR2_BASE_LIMITS = BaseLimits(speed_m_s=0.5, turn_rad_s=1.0, accel_m_s2=0.25, turn_accel_rad_s2=0.5)


def base_placement(pose) -> pin.SE3:
    """A planar base pose (x, y, yaw) as the placement of the base in the world."""
    x, y, yaw = (float(v) for v in pose[:3])
    return pin.SE3(pin.rpy.rpyToMatrix(0.0, 0.0, yaw), np.array([x, y, 0.0]))


def wrap_angle(angle: float) -> float:
    """``angle`` in [-pi, pi): a turn the short way round."""
    return (angle + math.pi) % (2 * math.pi) - math.pi


def _leg_time(distance: float, speed: float, accel: float) -> float:
    """How long a rest-to-rest move of ``distance`` takes under a trapezoidal profile."""
    if distance <= 0:
        return 0.0
    ramp = speed / accel  # time to top speed
    if distance >= speed * ramp:  # reaches top speed
        return distance / speed + ramp
    return 2 * math.sqrt(distance / accel)


def _progress(t: float, duration: float, distance: float, speed: float, accel: float) -> float:
    """The fraction of a rest-to-rest move of ``distance`` done at time ``t`` of ``duration``
    (the same profile stretched to the leg's duration)."""
    if distance <= 0 or duration <= 0:
        return 1.0
    # the profile of the slowest axis is stretched to the leg's duration: accel a, top v
    v = speed
    a = accel
    natural = _leg_time(distance, v, a)
    scale = natural / duration
    v, a = v * scale, a * scale * scale
    ramp = min(v / a, duration / 2)
    top = a * ramp
    if t <= ramp:
        done = 0.5 * a * t * t
    elif t <= duration - ramp:
        done = 0.5 * a * ramp * ramp + top * (t - ramp)
    else:
        rest = duration - t
        done = distance - 0.5 * a * rest * rest
    return min(1.0, max(0.0, done / distance))


@dataclass(frozen=True)
class BasePath:
    """Waypoints (rows x, y, yaw; yaw unwrapped along the path) and the time each is reached."""

    poses: np.ndarray
    times: np.ndarray
    limits: BaseLimits = PR2_BASE_LIMITS

    @property
    def duration(self) -> float:
        return float(self.times[-1])

    @property
    def final(self) -> np.ndarray:
        return self.poses[-1]

    def sample(self, t: float) -> np.ndarray:
        """The base pose (x, y, yaw) at time ``t`` (clamped to the ends)."""
        if t <= 0:
            return self.poses[0].copy()
        if t >= self.times[-1]:
            return self.poses[-1].copy()
        k = int(np.searchsorted(self.times, t, side="right")) - 1
        a, b = self.poses[k], self.poses[k + 1]
        span = self.times[k + 1] - self.times[k]
        linear = float(np.hypot(*(b[:2] - a[:2])))
        turn = abs(float(b[2] - a[2]))
        lim = self.limits
        # progress along the leg, by the axis that sets its pace
        if _leg_time(linear, lim.speed_m_s, lim.accel_m_s2) >= _leg_time(turn, lim.turn_rad_s, lim.turn_accel_rad_s2):
            s = _progress(t - self.times[k], span, linear, lim.speed_m_s, lim.accel_m_s2)
        else:
            s = _progress(t - self.times[k], span, turn, lim.turn_rad_s, lim.turn_accel_rad_s2)
        return a + s * (b - a)

    def samples(self, step_m: float = 0.02, step_rad: float = 0.05) -> np.ndarray:
        """Poses along the path, no further apart than ``step_m`` and ``step_rad`` (for checks)."""
        out = [self.poses[0]]
        for a, b in zip(self.poses[:-1], self.poses[1:]):
            n = max(1, math.ceil(max(np.hypot(*(b[:2] - a[:2])) / step_m, abs(b[2] - a[2]) / step_rad)))
            out.extend(a + (b - a) * (k / n) for k in range(1, n + 1))
        return np.array(out)


def base_path(waypoints: np.ndarray, limits: BaseLimits = PR2_BASE_LIMITS) -> BasePath:
    """A timed path through ``waypoints`` (rows x, y, yaw in rad; yaw taken the short way
    round between two), each leg rest to rest within ``limits``."""
    points = np.atleast_2d(np.asarray(waypoints, dtype=float)).copy()
    for k in range(1, len(points)):  # unwrap: each turn the short way
        points[k, 2] = points[k - 1, 2] + wrap_angle(points[k, 2] - points[k - 1, 2])
    times = [0.0]
    for a, b in zip(points[:-1], points[1:]):
        linear = float(np.hypot(*(b[:2] - a[:2])))
        turn = abs(float(b[2] - a[2]))
        times.append(times[-1] + max(_leg_time(linear, limits.speed_m_s, limits.accel_m_s2),
                                     _leg_time(turn, limits.turn_rad_s, limits.turn_accel_rad_s2)))
    return BasePath(points, np.array(times), limits)
