"""The values a run or a sweep takes from its caller (a seed, a count of cases, a time budget),
checked once for the command line and the Python API alike: what one refuses, the other
refuses with the same words, as an :class:`~cutpour.errors.InputError`."""

from __future__ import annotations

import math

from cutpour.errors import InputError

__all__ = ["BadArgument", "MAX_CASES", "MAX_WORKERS", "seed", "case_count", "worker_count", "seconds"]

#: The most cases a sweep may have (a sweep file's ``cases`` and ``--cases`` alike): at 5 to 15
#: s a case, 100,000 cases are a week on two cores, already more than a sweep is for.
MAX_CASES = 100_000
#: The most worker processes a local pool starts.
MAX_WORKERS = 256


class BadArgument(InputError):
    """An argument refused: ``what`` it is and the ``problem`` with it (the command line says
    the problem after the option's name, the Python API after ``what``)."""

    def __init__(self, what: str, problem: str):
        super().__init__(f"{what}: {problem}")
        self.what, self.problem = what, problem


def _whole(value: object, what: str) -> int:
    if isinstance(value, bool) or not isinstance(value, int):
        raise BadArgument(what, f"expected a whole number, got {value!r}")
    return value


def seed(value: object, what: str = "seed") -> int:
    """A seed: a whole number, 0 or more."""
    value = _whole(value, what)
    if value < 0:
        raise BadArgument(what, f"expected a seed of 0 or more, got {value}")
    return value


def case_count(value: object, what: str = "cases") -> int:
    """How many cases: 1 to :data:`MAX_CASES`."""
    value = _whole(value, what)
    if not 1 <= value <= MAX_CASES:
        raise BadArgument(what, f"expected 1 to {MAX_CASES:,} cases, got {value:,}")
    return value


def worker_count(value: object, what: str = "workers") -> int:
    value = _whole(value, what)
    if not 1 <= value <= MAX_WORKERS:
        raise BadArgument(what, f"expected 1 to {MAX_WORKERS} workers, got {value}")
    return value


def seconds(value: object, what: str = "max_seconds") -> float:
    """A time budget (s): a finite number above 0."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise BadArgument(what, f"expected a number of seconds, got {value!r}")
    if not math.isfinite(value) or value <= 0:
        raise BadArgument(what, f"expected a finite number of seconds above 0, got {value!r}")
    return float(value)
