"""Running a sweep's cases, locally or on Ray, with nothing lost.

Every case runs through :func:`run_case`, whichever backend runs it, so its outcome is the same
on the local pool and on a Ray worker. The local pool runs each case in a process of its own
(forked from the sweep's process once it has loaded the modules and the robot's geometry that
every case reads, so that a case starts with them and nothing of one case's physics can reach
the next), at most ``workers`` at once, and
supervises them: a process that dies without an answer is run once more, then its case is
recorded as ``error`` with the reason. On Ray each case is one task (retried once by Ray when
its worker dies). Each finished case is appended to ``cases.jsonl`` and flushed before the next
is counted, so a killed sweep loses at most the cases in flight, and ``--resume`` goes on from
there (refusing when the sweep file changed since).
"""

from __future__ import annotations

import hashlib
import json
import logging
import multiprocessing
import os
import signal
import socket
import sys
import time
from collections.abc import Iterable, Iterator
from dataclasses import dataclass
from multiprocessing.connection import wait
from pathlib import Path
from typing import Any

import yaml

from cutpour.errors import InputError

__all__ = ["run_case", "prepare_workers", "LocalPool", "RayPool", "Results", "case_record", "error_record", "sweep_fingerprint"]


def case_record(case_id: int, values: dict, resampled: int, report: Any) -> dict:
    """The line of cases.jsonl for a finished run: what was varied and what came of it."""
    outcome = report.outcome or {}
    slices = outcome.get("slices", [])
    pours = outcome.get("pours", [])
    thick = [s["thickness_m"] * 1000 for s in slices]
    unrecovered = [f for f in report.failures if not f["recovered_by"] and not f.get("absorbed_by")]
    reason = (report.error or {}).get("message") or (unrecovered[0]["reason"] if unrecovered else "")
    if not reason and not report.expect["passed"]:
        failed = [c for c in report.expect["checks"] if not c["passed"]]
        reason = "; ".join(f"{c['check']}: expected {c['expected']}, got {c['actual']}" for c in failed)
    return {
        "id": case_id, "values": values, "resampled": resampled, "expect_met": bool(report.expect["passed"]),
        "status": report.status, "reason": reason,
        "failures": [[f["node"], f["reason"]] for f in report.failures],
        "slices": len(slices), "thickness_mm": [round(min(thick), 2), round(max(thick), 2)] if thick else None,
        "poured": min((p["in_target"] for p in pours), default=None),
        "spilled": max((p["spilled"] for p in pours), default=None),
        "retries": report.retries, "sim_time_s": round(report.sim_time_s, 4), "ticks": report.ticks,
        "wall_time_s": round(report.wall_time_s, 3),
    }


def error_record(spec: dict, reason: str, wall_time_s: float = 0.0) -> dict:
    """The line of cases.jsonl for a case that gave no report (impossible, or its worker died)."""
    return {"id": spec["id"], "values": spec["values"], "resampled": spec.get("resampled", 0), "expect_met": False,
            "status": "error", "reason": reason, "failures": [], "wall_time_s": round(wall_time_s, 3)}


def run_case(spec: dict) -> dict:
    """Run one case (``spec``: its id, values, scenario as data, output folder, whether to keep
    the trace) and return its record. Used by every backend."""
    from cutpour.files.diagnostics import InputErrors
    from cutpour.running.scenario_run import RunCrashed, RunOptions, run_scenario

    started = time.perf_counter()
    resampled = spec.get("resampled", 0)
    if spec.get("problem"):
        return error_record(spec, "no possible case: " + spec["problem"])
    out = Path(spec["out"])
    out.mkdir(parents=True, exist_ok=True)
    path = out / "scenario.yaml"
    path.write_text(yaml.safe_dump(spec["scenario"], sort_keys=False))
    try:
        report, _, _ = run_scenario(str(path), RunOptions(out=out, trace=spec.get("keep", False)))
    except RunCrashed as crash:
        return {**case_record(spec["id"], spec["values"], resampled, crash.report), "status": "error"}
    except InputErrors as errors:  # validated when drawn: a bug if it happens
        return error_record(spec, str(errors.diagnostics[0]), time.perf_counter() - started)
    return case_record(spec["id"], spec["values"], resampled, report)


def sweep_fingerprint(*files: Path, extra: str = "") -> str:
    """What the results were made from: every file a case reads (its name and its bytes), the
    version of cutpour, and ``extra`` (what was asked besides them, such as another seed),
    hashed."""
    from cutpour import __version__

    digest = hashlib.sha256(f"cutpour {__version__}\n".encode())
    for file in files:
        digest.update(f"{file.name}\n".encode())
        digest.update(file.read_bytes())
    digest.update(extra.encode())
    return digest.hexdigest()[:16]


def _not_a_record(record: object, cases: int) -> str:
    """Why a line of cases.jsonl is no record of one of this sweep's ``cases``, or ""."""
    if not isinstance(record, dict):
        return f"a case's record is a JSON object, not {type(record).__name__}"
    case_id = record.get("id")
    if isinstance(case_id, bool) or not isinstance(case_id, int):
        return f"a case's id is a whole number, not {case_id!r}"
    if not 0 <= case_id < cases:
        return f"case {case_id} is not one of this sweep's {cases} cases (0 to {cases - 1})"
    if not isinstance(record.get("values"), dict) or "expect_met" not in record:
        return f"the record of case {case_id} has no values or no expect_met"
    return ""


class Results:
    """The sweep's folder: ``sweep.json`` (what it was made from), ``cases.jsonl`` (a line per
    finished case, flushed at once), each case's folder, and ``summary.json``."""

    def __init__(self, folder: Path, fingerprint: str, cases: int, resume: bool):
        self.folder = folder
        self.file = folder / "cases.jsonl"
        meta = folder / "sweep.json"
        self.done: dict[int, dict] = {}
        if resume and meta.is_file():
            written = json.loads(meta.read_text())
            if written.get("fingerprint") != fingerprint:
                raise InputError(f"--resume: the sweep file or its scenario changed since {self.file} was written "
                                 "(run it without --resume to start again)")
            lines = self.file.read_text().splitlines() if self.file.is_file() else []
            for number, line in enumerate(lines, 1):
                try:
                    record = json.loads(line)
                except json.JSONDecodeError:
                    if number == len(lines):
                        continue  # the last line cut short by a kill: that case runs again
                    raise InputError(f"{self.file}:{number}: --resume: not a case's record (not JSON); "
                                     "run without --resume to start again") from None
                problem = _not_a_record(record, cases)
                if problem:
                    raise InputError(f"{self.file}:{number}: --resume: {problem}; run without --resume to start again")
                self.done[record["id"]] = record
        folder.mkdir(parents=True, exist_ok=True)
        meta.write_text(json.dumps({"fingerprint": fingerprint, "cases": cases}) + "\n")
        # what is kept, without a torn last line; nothing when starting again
        self.file.write_text("".join(json.dumps(r) + "\n" for r in self.done.values()))
        self._out = self.file.open("a")

    def add(self, record: dict) -> None:
        self.done[record["id"]] = record
        self._out.write(json.dumps(record) + "\n")
        self._out.flush()
        os.fsync(self._out.fileno())

    def close(self) -> None:
        self._out.close()


def _child(spec: dict, conn: Any) -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the supervisor stops the sweep, not each case
    try:
        conn.send(run_case(spec))
    finally:
        conn.close()


@dataclass
class _Running:
    spec: dict
    process: Any
    conn: Any
    tries: int


def _receive(conn: Any) -> dict | None:
    """The record a case's process sent, or None when it died without sending one."""
    try:
        return conn.recv() if conn.poll() else None
    except (EOFError, OSError):
        return None


def prepare_workers() -> None:
    """Load, in the sweep's own process, what every case reads and none changes: the modules a
    run imports and the robot's collision geometry (its meshes and hulls). A case's process,
    forked from it, starts with them; its world, its planners and its tree are its own."""
    import cutpour.running.scenario_run  # noqa: F401 - the run's modules, the nodes' among them
    from cutpour.kinematics.collision import load_robot_geometry

    load_robot_geometry()


class LocalPool:
    """At most ``workers`` cases at once, each in a forked process of its own, supervised."""

    name = "pool"

    def __init__(self, workers: int):
        self.workers = max(1, workers)
        self.context = multiprocessing.get_context("fork")

    def run(self, specs: Iterable[dict]) -> Iterator[dict]:
        prepare_workers()
        waiting = iter(specs)  # drawn as a worker is free for one
        running: dict[Any, _Running] = {}
        try:
            while True:
                while len(running) < self.workers and (spec := next(waiting, None)) is not None:
                    self._start(spec, 1, running)
                if not running:
                    break
                ready = wait([r.process.sentinel for r in running.values()] + [r.conn for r in running.values()])
                for key, job in list(running.items()):
                    if job.conn in ready or job.process.sentinel in ready:
                        record = _receive(job.conn)
                        job.process.join()
                        job.conn.close()
                        del running[key]
                        if record is not None:
                            yield record
                        elif job.tries < 2:  # the process died without an answer: once more
                            self._start(job.spec, job.tries + 1, running)
                        else:
                            yield error_record(job.spec, f"the worker died twice (exit code {job.process.exitcode})")
        finally:
            for job in running.values():
                job.process.kill()
                job.process.join()

    def _start(self, spec: dict, tries: int, running: dict) -> None:
        receive, send = self.context.Pipe(duplex=False)
        process = self.context.Process(target=_child, args=(spec, send), daemon=True)
        process.start()
        send.close()
        running[process.sentinel] = _Running(spec, process, receive, tries)


#: Where a sweep notes the local Ray cluster it started, to find one a killed sweep left behind.
RAY_NOTE = Path(os.environ.get("CUTPOUR_RAY_NOTE", Path.home() / ".cache" / "cutpour" / "ray-cluster.json"))


class RayPool:
    """One Ray task per case (the same :func:`run_case`), on an existing cluster (``address``)
    or on a local one it starts and shuts down when the sweep ends (on SIGINT too). A local
    cluster that a killed sweep left behind is stopped before a new one starts."""

    name = "ray"

    def __init__(self, address: str | None, workers: int):
        self.address, self.workers = address, max(1, workers)

    def run(self, specs: Iterable[dict]) -> Iterator[dict]:
        import ray

        started_here = self.address is None
        if started_here:
            _stop_left_behind()
            ray.init(num_cpus=self.workers, include_dashboard=False, log_to_driver=False, logging_level=logging.ERROR,
                     runtime_env={"env_vars": {"PYTHONPATH": os.pathsep.join(sys.path)}})
            _note_cluster(ray)
        else:
            _check_answers(self.address)
            ray.init(address=self.address, log_to_driver=False, logging_level=logging.ERROR)
        try:
            task = ray.remote(max_retries=1, num_cpus=1)(run_case)
            pending = {task.remote(spec): spec for spec in specs}
            while pending:
                ready, _ = ray.wait(list(pending), num_returns=1)
                spec = pending.pop(ready[0])
                try:
                    yield ray.get(ready[0])
                except Exception as error:  # noqa: BLE001 - a task whose worker died twice
                    yield error_record(spec, f"the Ray task failed twice: {type(error).__name__}: {str(error)[:200]}")
        finally:
            ray.shutdown()
            if started_here:
                RAY_NOTE.unlink(missing_ok=True)


#: How long to wait for a Ray cluster's address to answer before the sweep says it does not
#: (s): Ray itself waits minutes for a cluster that is not there, and says nothing meanwhile.
RAY_CONNECT_TIMEOUT_S = 5.0


def _check_answers(address: str) -> None:
    """An InputError unless something listens at ``address`` (``host:port``, or
    ``ray://host:port``); ``auto`` is left to Ray, which finds a cluster of this machine."""
    if address == "auto":
        return
    where = address.removeprefix("ray://")
    host, sep, port = where.rpartition(":")
    if not sep or not host or not port.isdigit() or not 0 < int(port) < 65536:
        raise InputError(f"--ray {address}: expected host:port (or ray://host:port, or auto)")
    try:
        socket.create_connection((host.strip("[]"), int(port)), timeout=RAY_CONNECT_TIMEOUT_S).close()
    except OSError as error:
        why = error.strerror or type(error).__name__
        raise InputError(f"--ray {address}: no Ray cluster answers there ({why.lower()}, waited at most "
                         f"{RAY_CONNECT_TIMEOUT_S:g} s); start one with `ray start --head`, or leave "
                         "out the address to start a local one") from None


def _note_cluster(ray: Any) -> None:
    """Note the sweep and the session folder of the local cluster it started: every process of
    that cluster names the folder on its command line."""
    session = ray._private.worker._global_node.get_session_dir_path()
    RAY_NOTE.parent.mkdir(parents=True, exist_ok=True)
    RAY_NOTE.write_text(json.dumps({"pid": os.getpid(), "session": session}))


def _stop_left_behind() -> None:
    """The processes of a local cluster whose sweep is gone (killed) are stopped, and only
    those: other Ray clusters on the machine are left alone."""
    if not RAY_NOTE.is_file():
        return
    try:
        note = json.loads(RAY_NOTE.read_text())
    except json.JSONDecodeError:
        note = None
    if not isinstance(note, dict):
        RAY_NOTE.unlink(missing_ok=True)  # nothing to find by it
        return
    try:
        os.kill(int(note.get("pid")), 0)
        return  # its sweep is still running: leave it to that sweep
    except (ProcessLookupError, ValueError, TypeError):
        pass
    except PermissionError:
        return
    session = note.get("session")
    for pid in _processes_naming(session) if session else []:
        try:
            os.kill(pid, signal.SIGKILL)
        except (ProcessLookupError, PermissionError):
            pass
    RAY_NOTE.unlink(missing_ok=True)


def _processes_naming(text: str) -> list[int]:
    """The processes whose command line holds ``text``."""
    found = []
    for entry in Path("/proc").glob("[0-9]*"):
        try:
            if text in (entry / "cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace"):
                found.append(int(entry.name))
        except OSError:
            continue
    return [pid for pid in found if pid != os.getpid()]


def pick_backend(workers: int | None, ray: str | bool | None) -> Any:
    count = workers or os.cpu_count() or 1
    if ray:
        return RayPool(None if ray is True else str(ray), count)
    return LocalPool(count)

