"""Run sweep members: skip the complete ones, run the rest in worker processes or on a Dask cluster.

Each member runs :func:`run_member` in its own folder. A member whose folder already
holds a ``summary.json`` with status ``ok`` and a ``case.yaml`` of the same resolved case
(same :func:`~ispher.sweep.members.case_fingerprint`) is complete and is not run again,
so a sweep killed midway and started again runs only what is missing. A member that
fails (its run's status is ``failed``, or it raises) is recorded as failed and the
others go on.

Backends: :class:`LocalPool` (``concurrent.futures.ProcessPoolExecutor``, spawned
workers, one numba thread each) and :class:`DaskCluster` (``dask.distributed``, the
optional extra ``ispher[cluster]``). Both take ``(name, case_text, out_dir)`` tasks and
yield ``(name, summary dict)`` as members finish; used as context managers they keep
their workers (or the cluster connection) between runs.
"""
from __future__ import annotations

import json
import multiprocessing
import os
import sys
import time
import traceback
import uuid
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from .members import ResolvedMember, SweepError, case_fingerprint

__all__ = ["MemberOutcome", "SweepProgress", "LocalPool", "DaskCluster", "make_backend", "run_member",
           "completed_summary", "run_members"]


@dataclass
class MemberOutcome:
    """What one member gave: its run summary (as in summary.json), and whether it was skipped."""

    status: str
    reason: str | None
    summary: dict = field(default_factory=dict)
    skipped: bool = False


#: numba threads of each member in this worker process (set by the pool's initializer)
_WORKER_THREADS = 1


def _init_worker(threads: int = 1) -> None:
    """A pool worker's start: its members get ``threads`` numba threads (see :func:`_limit_numba_threads`)."""
    global _WORKER_THREADS
    _WORKER_THREADS = max(1, int(threads))
    _limit_numba_threads()


def worker_threads(workers: int, cores: int | None = None) -> int:
    """The numba threads of each of ``workers`` worker processes on ``cores`` cores: the cores
    shared out, at least one (2 cores: one member at a time gets both, two get one each)."""
    return max(1, (cores or os.cpu_count() or 1) // max(1, workers))


def _limit_numba_threads() -> None:
    """The numba threads of a member in a worker process: the pool's share of the cores
    (:func:`worker_threads`), one in a Dask worker. The members are the parallelism, and a
    member must not ask for a core another member holds (numba's OpenMP barrier then waits
    ~100x longer).

    In the calling process itself (an in-process run, e.g. from a test) nothing is changed:
    numba refuses a ``NUMBA_NUM_THREADS`` that differs from the thread pool it launched, so
    setting or later restoring the variable there breaks every parallel kernel after it.
    """
    in_dask = _in_dask_worker()
    if multiprocessing.parent_process() is None and not in_dask:
        return
    threads = 1 if in_dask else _WORKER_THREADS
    cap = os.environ.get("NUMBA_NUM_THREADS", "")
    if cap.isdigit() and int(cap) > 0:  # the user's (inherited) limit stands
        threads = min(threads, int(cap))
    if "numba" in sys.modules:
        import numba

        numba.set_num_threads(min(threads, numba.config.NUMBA_NUM_THREADS))
    else:
        os.environ["NUMBA_NUM_THREADS"] = str(threads)


def _in_dask_worker() -> bool:
    if "distributed" not in sys.modules:
        return False
    try:
        from distributed import get_worker

        get_worker()
        return True
    except (ImportError, ValueError):
        return False


def run_member(case_text: str, out_dir: str, command: str | None = None) -> dict:
    """Run one member's resolved case (YAML text) into ``out_dir``; its summary as a dict.

    Never raises for a failed member: an exception (a geometry error, a crash in the
    solver) becomes ``status: failed`` with the error as ``reason``, and is written to
    ``out_dir/summary.json`` so that the sweep table and a re-run see it. Top-level and
    picklable so process pools and Dask workers can call it.
    """
    _limit_numba_threads()
    import yaml

    from ..case import case_from_dict
    from ..simulation import Simulation

    t0 = time.perf_counter()
    out = Path(out_dir)
    try:
        case = case_from_dict(yaml.safe_load(case_text), source=str(out / "case.yaml"))
        result = Simulation(case, out_dir=out, progress=False, command=command).run()
        return result.summary
    except Exception as err:  # noqa: BLE001 - a member's crash must not stop the sweep
        from ..io import write_summary

        summary = {"status": "failed", "reason": f"{type(err).__name__}: {err}",
                   "wall_time_s": time.perf_counter() - t0, "probes": {},
                   "traceback": traceback.format_exc(limit=8)}
        out.mkdir(parents=True, exist_ok=True)
        write_summary(out / "summary.json", summary)
        return summary


def completed_summary(member: ResolvedMember, out_dir: Path, *, keep_failed: bool = False) -> dict | None:
    """The summary of a member already complete in ``out_dir`` (status ok, same resolved case), else None.

    ``keep_failed``: a run that a guard stopped (``status: failed`` with a ``guard`` other than
    ``interrupted``) also counts as complete: the solver is deterministic, so running the same case
    again fails the same way (for re-measuring a finished sweep). A crash or an interrupted run
    is always run again."""
    from ..case import CaseError, load_case

    try:
        summary = json.loads((out_dir / "summary.json").read_text())
    except (OSError, ValueError):
        return None
    if not isinstance(summary, dict):
        return None
    guard_stop = summary.get("status") == "failed" and summary.get("guard") not in (None, "interrupted")
    if summary.get("status") != "ok" and not (keep_failed and guard_stop):
        return None
    try:
        done_case = load_case(out_dir / "case.yaml")
    except CaseError:
        return None
    return summary if case_fingerprint(done_case) == member.fingerprint else None


class SweepProgress:
    """Members done / running / failed: one line rewritten in place on a terminal, a line per
    finished member otherwise, nothing when ``enabled`` is false or under ``CI``."""

    def __init__(self, total: int, *, workers: int, enabled: bool = True, stream=None):
        self.stream = stream if stream is not None else sys.stderr
        self.tty = enabled and hasattr(self.stream, "isatty") and self.stream.isatty()
        self.enabled = enabled and (self.tty or not os.environ.get("CI"))
        self.total, self.workers = total, max(1, workers)
        self.done = self.failed = self.skipped = 0
        self.started = 0
        self._t0 = time.perf_counter()

    @property
    def running(self) -> int:
        return max(0, min(self.workers, self.started - self.done))

    def line(self) -> str:
        wall = time.perf_counter() - self._t0
        extra = f", {self.skipped} already complete" if self.skipped else ""
        return (f"sweep: {self.done}/{self.total} done ({self.failed} failed{extra}), {self.running} running, "
                f"{self.total - self.done - self.running} queued, {wall:.0f} s")

    def start(self, n_to_run: int, n_skipped: int) -> None:
        self.skipped = self.done = n_skipped
        self.started = n_skipped + n_to_run
        self._write(self.line())

    def member_done(self, name: str, outcome: MemberOutcome) -> None:
        self.done += 1
        self.failed += outcome.status != "ok"
        if self.tty:
            self._write(self.line())
        else:
            what = "ok" if outcome.status == "ok" else f"FAILED: {outcome.reason}"
            self._write(f"{self.line()}  [{name}: {what}]")

    def close(self) -> None:
        if self.enabled and self.tty:
            self.stream.write("\n")
            self.stream.flush()

    def _write(self, text: str) -> None:
        if not self.enabled:
            return
        self.stream.write(("\r" + text + "   ") if self.tty else text + "\n")
        self.stream.flush()


Task = tuple[str, str, str]  # (member name, resolved case text, output folder)


class LocalPool:
    """Members in ``jobs`` spawned worker processes (spawn, not fork: numba and threads).

    Used as a context manager the pool stays up between :meth:`run` calls (a calibration's
    evaluations then pay the worker start-up and JIT-cache load once); otherwise each
    :meth:`run` starts and stops its own pool.
    """

    def __init__(self, jobs: int | None = None):
        self.jobs = max(1, int(jobs or os.cpu_count() or 1))
        self._pool = None
        self._depth = 0

    @property
    def workers(self) -> int:
        return self.jobs

    def _new_pool(self, n: int):
        import multiprocessing
        from concurrent.futures import ProcessPoolExecutor

        return ProcessPoolExecutor(max_workers=n, mp_context=multiprocessing.get_context("spawn"),
                                   initializer=_init_worker, initargs=(worker_threads(n),))

    def __enter__(self):
        if self._pool is None:
            self._pool = self._new_pool(self.jobs)
        self._depth += 1
        return self

    def __exit__(self, *exc):
        self._depth -= 1
        if self._depth == 0:
            self._pool.shutdown(cancel_futures=True)
            self._pool = None

    def run(self, tasks: Sequence[Task], command: str | None = None) -> Iterator[tuple[str, dict]]:
        from concurrent.futures import as_completed

        if not tasks:
            return
        pool = self._pool or self._new_pool(min(self.jobs, len(tasks)))
        try:
            futures = {pool.submit(run_member, text, out, command): name for name, text, out in tasks}
            for fut in as_completed(futures):
                yield futures[fut], _result_or_failure(fut)
        finally:
            if pool is not self._pool:
                pool.shutdown(cancel_futures=True)


class DaskCluster:
    """Members on a ``dask.distributed`` scheduler at ``address`` (``tcp://host:port``), or on a
    given ``Client``. Each member is one task; a worker that dies fails only its member.

    The workers write each member's folder themselves, so they must see the sweep
    directory under the same path (a shared file system) and have ispher installed."""

    def __init__(self, address: str | None = None, *, client=None):
        try:
            import distributed  # noqa: F401
        except ImportError:
            raise SweepError([f"--scheduler {address}: running on a Dask cluster needs dask.distributed, "
                              "which is not installed; install the extra: pip install 'ispher[cluster]' "
                              "(or pip install 'dask[distributed]')"]) from None
        self.address, self._client, self._own = address, client, False
        self._depth = 0

    def __enter__(self):
        self._connect()
        self._depth += 1
        return self

    def __exit__(self, *exc):
        self._depth -= 1
        if self._depth == 0:
            self._disconnect()

    def _disconnect(self) -> None:
        if self._own and self._client is not None:
            self._client.close()
            self._client, self._own = None, False

    def _connect(self):
        if self._client is None:
            from distributed import Client

            try:
                self._client = Client(self.address, timeout="10s")
            except (OSError, TimeoutError) as err:
                raise SweepError([f"--scheduler {self.address}: cannot reach the Dask scheduler ({err})"]) from None
            self._own = True
        return self._client

    @property
    def workers(self) -> int:
        info = self._connect().scheduler_info()
        return max(1, sum(w.get("nthreads", 1) for w in info.get("workers", {}).values()))

    def run(self, tasks: Sequence[Task], command: str | None = None) -> Iterator[tuple[str, dict]]:
        from distributed import as_completed

        client = self._connect()
        try:
            futures = {client.submit(run_member, text, out, command, key=f"ispher-member-{name}-{uuid.uuid4().hex[:8]}",
                                     pure=False, retries=0): name for name, text, out in tasks}
            for fut in as_completed(futures):
                yield futures[fut], _result_or_failure(fut)
        finally:
            if self._depth == 0:
                self._disconnect()


def _result_or_failure(fut) -> dict:
    """A future's member summary; a worker that died or could not unpickle gives a failed one."""
    try:
        return fut.result()
    except Exception as err:  # noqa: BLE001 - e.g. BrokenProcessPool, a killed Dask worker
        return {"status": "failed", "reason": f"the worker running this member died: {type(err).__name__}: {err}",
                "probes": {}}


def make_backend(*, jobs: int | None = None, scheduler: str | None = None):
    """:class:`DaskCluster` for a ``tcp://`` scheduler address, else :class:`LocalPool`."""
    if scheduler:
        if not scheduler.startswith(("tcp://", "tls://", "inproc://", "ws://", "wss://")):
            raise SweepError([f"--scheduler {scheduler}: expected a Dask scheduler address such as "
                              "tcp://host:8786"])
        return DaskCluster(scheduler)
    return LocalPool(jobs)


def run_members(members: Sequence[ResolvedMember], out_dir: Path, *, backend, progress: SweepProgress | None = None,
                command: str | None = None, on_done: Callable[[str, MemberOutcome], None] | None = None,
                keep_failed: bool = False) -> dict[str, MemberOutcome]:
    """Run every member not already complete under ``out_dir/<member name>``; outcomes by name.

    ``on_done(name, outcome)`` is called as each member finishes (skipped ones first), e.g.
    to rewrite the sweep table so that it is current if the sweep is stopped.
    """
    outcomes: dict[str, MemberOutcome] = {}
    tasks: list[Task] = []
    for m in members:
        folder = out_dir / m.name
        done = completed_summary(m, folder, keep_failed=keep_failed)
        if done is not None:
            outcomes[m.name] = MemberOutcome(done["status"], done.get("reason"), done, skipped=True)
        else:
            tasks.append((m.name, m.case_text, str(folder)))
    if progress is not None:
        progress.start(len(tasks), len(outcomes))
    if on_done is not None:
        for name, outcome in list(outcomes.items()):
            on_done(name, outcome)
    try:
        for name, summary in backend.run(tasks, command):
            outcome = MemberOutcome(summary.get("status", "failed"), summary.get("reason"), summary)
            outcomes[name] = outcome
            if progress is not None:
                progress.member_done(name, outcome)
            if on_done is not None:
                on_done(name, outcome)
    finally:
        if progress is not None:
            progress.close()
    return outcomes
