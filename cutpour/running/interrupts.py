"""Ctrl-C and SIGTERM: a run that is stopped keeps what it did.

A signal that struck anywhere in a tick would leave the world, the trace and the states each
part way through their tick. So the first SIGINT or SIGTERM during a run only asks it to stop:
the tick loop ends after the tick under way, the run is reported as ``interrupted`` with its
outcome, failures, trace and states so far, and the command exits 130 (SIGINT) or 143
(SIGTERM), as a shell reports a process stopped by that signal. A second one does not wait
for the tick: it raises :class:`Interrupted` at once, and the run still writes what it has.

Outside a run (loading files, a sweep's supervisor), SIGTERM raises :class:`Interrupted` as
Ctrl-C raises KeyboardInterrupt, so that every command stops the same way.
"""

from __future__ import annotations

import signal
import threading
from types import FrameType

__all__ = ["Interrupted", "StopRequests", "terminate_as_interrupt", "exit_code"]

HANDLED = (signal.SIGINT, signal.SIGTERM)


def exit_code(signum: int) -> int:
    """What a shell reports for a process stopped by ``signum``: 128 + its number."""
    return 128 + int(signum)


class Interrupted(KeyboardInterrupt):
    """A run or a command stopped by SIGINT or SIGTERM (a KeyboardInterrupt, so that code
    written to stop on Ctrl-C stops on either). ``report`` is the interrupted run's report when
    a run was under way."""

    def __init__(self, signum: int, report: object = None):
        super().__init__(signal.Signals(signum).name)
        self.signum, self.report = int(signum), report

    @property
    def signal_name(self) -> str:
        return signal.Signals(self.signum).name

    @property
    def exit_code(self) -> int:
        return exit_code(self.signum)


def _raise(signum: int, frame: FrameType | None) -> None:
    raise Interrupted(signum)


def terminate_as_interrupt() -> None:
    """SIGTERM raises :class:`Interrupted`, as SIGINT raises KeyboardInterrupt (main thread only)."""
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGTERM, _raise)


class StopRequests:
    """While entered (in the main thread), SIGINT and SIGTERM ask the run to stop at the end of
    its tick (``requested`` is the signal's number) and a second one raises
    :class:`Interrupted`. A signal the process ignores stays ignored (a sweep's case process
    leaves Ctrl-C to its supervisor); in another thread nothing changes and nothing is asked."""

    def __init__(self) -> None:
        self.requested: int | None = None
        self._before: dict[int, object] = {}

    def __call__(self) -> bool:
        if threading.current_thread() is threading.main_thread():
            # a signal that another thread took (a library's: a planner's blocks them) is only marked
            # pending, and Python runs its handler at a moment of its own; asking the signal
            # mask runs the handlers of those pending now (CPython checks signals after it)
            signal.pthread_sigmask(signal.SIG_BLOCK, ())
        return self.requested is not None

    def _handle(self, signum: int, frame: FrameType | None) -> None:
        if self.requested is not None:
            raise Interrupted(signum)
        self.requested = signum

    def __enter__(self) -> "StopRequests":
        if threading.current_thread() is threading.main_thread():
            for signum in HANDLED:
                if signal.getsignal(signum) is not signal.SIG_IGN:
                    self._before[signum] = signal.signal(signum, self._handle)
        return self

    def __exit__(self, *exc: object) -> None:
        for signum, handler in self._before.items():
            signal.signal(signum, handler)
        self._before.clear()
