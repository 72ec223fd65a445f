"""Where a sweep's trials run: the standard library's process pool, or a Dask cluster.

Both are ``concurrent.futures`` executors and run the same picklable call, :func:`execute`, so a
sweep gives the same table on either. What the process pool needs beyond the standard library:

- **daemonic workers**, as Dask's are: a trial's log is then written in the trial's own process
  (:class:`~pushcli.log.writer.LogWriter` hands it to a second process only where a process may
  have children), so a worker that is killed or terminated leaves no writer process behind, and a
  sweep uses one core per trial (2 workers on 2 cores run as fast as with a writer process each);
- **a dead worker** (killed, or crashed in native code) breaks the whole pool: every trial in
  flight then fails with ``BrokenProcessPool``. Those trials are run again, one at a time in a
  fresh pool; one that breaks its pool alone is the culprit and becomes a failed row;
- **stopping**: workers ignore SIGINT between trials and take it during one (a terminal's Ctrl-C
  reaches the whole process group); when the sweep is interrupted any other way the workers are
  told through an event and interrupt their own trial, whose log is then finished; a worker
  whose sweep process has died (a kill -9) exits within a second, so a resumed sweep never races
  an orphan for a trial's log.
"""

from __future__ import annotations

import concurrent.futures as cf
import importlib
import multiprocessing
import multiprocessing.context
import os
import signal
import threading
import time
from collections import deque
from collections.abc import Callable
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Protocol

from pushcli.config.types import TrialSpec
from pushcli.errors import InputError
from pushcli.summaries import RunSummary

TrialFunction = Callable[[TrialSpec, int, Path], RunSummary]
#: Seconds between a worker's checks for its sweep process and for the stop event.
WATCH_PERIOD = 0.2


@dataclass(frozen=True)
class Job:
    """One trial to run: ``run(trial, seed, out_dir)``; ``id`` is the trial's id in the sweep."""

    id: int
    trial: TrialSpec
    seed: int
    out_dir: Path


@dataclass(frozen=True)
class Outcome:
    """What a trial gave: its summary (docs/summaries.md#keys-of-every-run), or the error that ended it."""

    id: int
    summary: RunSummary | None
    error: str | None = None


def execute(run: TrialFunction, job: Job) -> Outcome:
    """Run one trial; an exception becomes the outcome's error (KeyboardInterrupt is passed on)."""
    try:
        return Outcome(job.id, run(job.trial, job.seed, job.out_dir))
    except Exception as exc:
        text = " ".join(str(exc).split()) or "(no message)"
        return Outcome(job.id, None, f"{type(exc).__name__}: {text}")


_running: list[int] = [0]  # in a pool worker: the number of the trial it runs, 0 between trials


def _pool_execute(run: TrialFunction, job: Job) -> Outcome:
    """:func:`execute` in a pool worker: SIGINT interrupts the trial, and only the trial."""
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    _running[0] = job.id + 1
    try:
        return execute(run, job)
    finally:
        _running[0] = 0
        signal.signal(signal.SIGINT, previous)


def _warm_up() -> None:
    """A worker's first call: import what its trials will run (the commands of their tasks)."""
    for module in ("pushcli.sweep.worker", "pushcli.runner.push", "pushcli.runner.predict", "pushcli.runner.explore"):
        importlib.import_module(module)


def _watch(stop: Any, parent: int) -> None:
    """A worker's watchdog: exit when the sweep process is gone; on ``stop``, interrupt the trial
    running (once: a second SIGINT would cut its log's finishing short)."""
    interrupted = 0
    while True:
        if os.getppid() != parent:
            os._exit(1)
        if stop.is_set() and _running[0] not in (0, interrupted):
            interrupted = _running[0]
            os.kill(os.getpid(), signal.SIGINT)
        time.sleep(WATCH_PERIOD)


def _worker_init(stop: Any) -> None:
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    threading.Thread(target=_watch, args=(stop, os.getppid()), daemon=True, name="pushcli-watch").start()


class _Worker(multiprocessing.context.SpawnProcess):
    """A pool worker: a fresh interpreter (spawn), daemonic."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self.daemon = True


class _WorkerContext(multiprocessing.context.SpawnContext):
    Process = _Worker


def _context() -> multiprocessing.context.BaseContext:
    """Workers start as fresh interpreters (spawn): safe while the sweep's own threads run (the
    progress bar), and each worker's parent is the sweep process, which its watchdog checks on."""
    return _WorkerContext()


class Backend(Protocol):
    """What the sweep loop needs of an executor."""

    def submit(self, run: TrialFunction, job: Job) -> cf.Future[Outcome]: ...

    def capacity(self) -> int: ...

    def broken(self, error: BaseException) -> bool: ...

    def restart(self) -> None: ...

    def interrupt(self) -> None: ...

    def close(self, cancel: bool) -> None: ...


class ProcessBackend:
    """The standard library's process pool, ``workers`` trials at a time (see the module)."""

    def __init__(self, workers: int) -> None:
        self.workers = workers
        self._context = _context()
        self._stop = self._context.Event()
        self._pool = self._new()
        # Start every worker now: each imports the trial runners while the sweep is planned, not
        # when its first trial arrives (a worker's start is a fixed cost a short sweep feels).
        for _ in range(workers):
            self._pool.submit(_warm_up)

    def _new(self) -> cf.ProcessPoolExecutor:
        return cf.ProcessPoolExecutor(
            self.workers, mp_context=self._context, initializer=_worker_init, initargs=(self._stop,)
        )

    def submit(self, run: TrialFunction, job: Job) -> cf.Future[Outcome]:
        """Start a trial."""
        return self._pool.submit(_pool_execute, run, job)

    def capacity(self) -> int:
        """Trials in flight at once: one per worker (so that a broken pool names its suspects)."""
        return self.workers

    def broken(self, error: BaseException) -> bool:
        """A worker died (the pool is unusable)."""
        return isinstance(error, BrokenProcessPool)

    def restart(self) -> None:
        """A fresh pool after a broken one."""
        self._pool.shutdown(wait=False, cancel_futures=True)
        self._pool = self._new()

    def interrupt(self) -> None:
        """Tell the workers to interrupt the trials they run."""
        self._stop.set()

    def close(self, cancel: bool) -> None:
        """Shut the pool down (cancelling what has not started)."""
        self._pool.shutdown(wait=True, cancel_futures=cancel)


class DaskBackend:
    """A Dask distributed cluster, through its ``concurrent.futures`` executor.

    Raises
    ------
    InputError
        When the ``cluster`` extra is not installed or the scheduler cannot be reached.
    """

    def __init__(self, address: str) -> None:
        try:
            distributed: Any = importlib.import_module("distributed")  # the optional extra: only when asked
        except ImportError:
            raise InputError("--scheduler needs Dask's distributed scheduler: pip install 'pushcli[cluster]'") from None
        try:
            self.client = distributed.Client(address, timeout="10s")
        except (OSError, TimeoutError, ValueError) as exc:
            raise InputError(f"--scheduler {address}: cannot connect to a Dask scheduler ({exc})") from None
        self._executor = self.client.get_executor(pure=False)

    def submit(self, run: TrialFunction, job: Job) -> cf.Future[Outcome]:
        """Start a trial on the cluster."""
        future: cf.Future[Outcome] = self._executor.submit(execute, run, job)
        return future

    def capacity(self) -> int:
        """Trials in flight at once: twice the cluster's worker threads, so none waits for work."""
        threads = int(sum(self.client.nthreads().values()))
        return max(2, 2 * threads)

    def broken(self, error: BaseException) -> bool:
        """Never: the scheduler itself reruns the trials of a lost worker (and gives up with
        ``KilledWorker``, which becomes the trial's error)."""
        return False

    def restart(self) -> None:
        """Nothing to restart."""

    def interrupt(self) -> None:
        """Cancel what has not started; trials running on workers finish on their own."""
        self._executor.shutdown(wait=False)

    def close(self, cancel: bool) -> None:
        """Disconnect from the scheduler."""
        self._executor.shutdown(wait=not cancel)
        self.client.close()


def run_jobs(
    jobs: list[Job], backend: Backend, run: TrialFunction, record: Callable[[Outcome], None], grace: float = 30.0
) -> None:
    """Run jobs, calling ``record`` with each outcome as it arrives (in the calling thread).

    Trials that were in flight when a worker died are run again one at a time; one that breaks
    the pool when it runs alone is recorded as failed. On KeyboardInterrupt (or any other
    interruption) the running trials are interrupted, the outcomes that arrive within ``grace``
    seconds are recorded (an interrupted trial's is not), and the interruption is raised again.
    """
    queue: deque[Job] = deque(jobs)
    suspects: deque[Job] = deque()
    flight: dict[cf.Future[Outcome], tuple[Job, bool]] = {}  # future -> job, runs alone as a suspect
    broken = False
    try:
        while queue or suspects or flight:
            if broken and not flight:
                backend.restart()
                broken = False
            if not broken:
                broken = _fill(backend, run, queue, suspects, flight)
            done, _ = cf.wait(flight, timeout=1.0, return_when=cf.FIRST_COMPLETED)
            for future in done:
                job, alone = flight.pop(future)
                error = cf.CancelledError("the executor cancelled it") if future.cancelled() else future.exception()
                if error is None:
                    record(future.result())
                elif backend.broken(error):
                    broken = True
                    if alone:
                        record(
                            Outcome(job.id, None, "the worker process died running this trial (also when run alone)")
                        )
                    else:
                        suspects.append(job)
                else:
                    record(Outcome(job.id, None, f"{type(error).__name__}: {error}"))
    except BaseException:
        _drain(backend, flight, record, grace)
        raise


def _fill(
    backend: Backend,
    run: TrialFunction,
    queue: deque[Job],
    suspects: deque[Job],
    flight: dict[cf.Future[Outcome], tuple[Job, bool]],
) -> bool:
    """Start trials: a suspect alone when the pool is idle, else queued ones up to the capacity.
    Return True when the pool turned out broken (a worker died since the last look)."""
    while True:
        if suspects and not flight:
            job, alone, source = suspects[0], True, suspects
        elif not suspects and queue and len(flight) < backend.capacity():
            job, alone, source = queue[0], False, queue
        else:
            return False
        try:
            future = backend.submit(run, job)
        except Exception as exc:
            if backend.broken(exc):
                return True  # the job stays where it was, for the fresh pool
            raise
        source.popleft()
        flight[future] = (job, alone)
        if alone:
            return False  # nothing else until it is done


def _drain(
    backend: Backend,
    flight: dict[cf.Future[Outcome], tuple[Job, bool]],
    record: Callable[[Outcome], None],
    grace: float,
) -> None:
    """After an interruption: stop the running trials, record what finished properly meanwhile."""
    backend.interrupt()
    try:
        done, _ = cf.wait(flight, timeout=grace)
    except BaseException:  # a second Ctrl-C: leave at once
        return
    for future in done:
        if not future.cancelled() and future.exception() is None:
            record(future.result())
