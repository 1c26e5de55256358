"""Running samples: in this process, on a local process pool, or on a Dask cluster.

Every backend yields :class:`~lfw.dataset.worker.SampleResult` objects in completion
order; workers render and write files, the caller writes the log. A sample's
files depend only on the sample and the options, so all backends give the
same bytes. Workers use one OpenCV thread each. Runs with enough samples
a worker use the compiled kernels (warmed in the parent before forking);
smaller ones the NumPy twins, which give the same bytes without loading Numba.
"""
from __future__ import annotations

import multiprocessing
import os
import sys
import threading
from collections.abc import Generator
from concurrent.futures import FIRST_COMPLETED, ProcessPoolExecutor, wait
from contextlib import contextmanager

from lfw import jit, pairs_pass, render  # noqa: F401 - imported: their kernels are registered for jit.warm()
from lfw.dataset.orphans import guard_worker
from lfw.dataset.worker import SampleResult, process_sample
from lfw.io import pngruns  # noqa: F401 - (the mask's kernel)

#: Seconds to wait for a Dask scheduler before giving up.
DASK_CONNECT_TIMEOUT = 5.0


class SchedulerError(RuntimeError):
    """The Dask scheduler cannot be reached (or dask is not installed)."""


def default_workers() -> int:
    return os.cpu_count() or 1


def run_samples(template, samples: list, options, size=None, workers: int | None = None,
                scheduler: str | None = None,
                stop: threading.Event | None = None) -> Generator[SampleResult, None, None]:
    """Render and write ``samples``; yields results as they complete.

    ``scheduler``: a Dask scheduler address (e.g. ``tcp://10.0.0.5:8786``);
    otherwise ``workers`` local processes (default: all cores; 1 = here).
    Once ``stop`` is set nothing new starts, and the samples already being
    rendered are still yielded (their files are written: the caller logs
    them). Closing the generator early cancels what has not started.
    """
    stop = stop or threading.Event()
    if scheduler:
        return _run_dask(template, samples, options, size, scheduler, stop)
    workers = default_workers() if workers is None else max(1, int(workers))
    if workers == 1 or len(samples) <= 1:
        return _run_here(template, samples, options, size, stop)
    return _run_pool(template, samples, options, size, min(workers, len(samples)), stop)


def _small_run(count: int, workers: int) -> bool:
    """Too few samples a worker to repay loading the compiled kernels (same bytes either way)."""
    return count < jit.COMPILE_MIN_SAMPLES * max(1, workers)


@contextmanager
def _one_cv2_thread():
    import cv2
    before = cv2.getNumThreads()
    cv2.setNumThreads(1)
    try:
        yield
    finally:
        cv2.setNumThreads(before)


def _run_here(template, samples, options, size, stop):
    with _one_cv2_thread(), jit.numpy_only(_small_run(len(samples), 1)):
        for sample in samples:
            if stop.is_set():
                return
            yield process_sample(template, sample, options, size)


_WORKER_STATE: dict = {}


def _init_worker(template, options, size, set_cv2_threads=True, numpy_only=False,
                 parent: int | None = None) -> None:
    guard_worker(parent)  # exit with the parent, however it dies
    if set_cv2_threads:  # a forked child inherits the parent's single OpenCV thread instead
        import cv2
        cv2.setNumThreads(1)
    jit.set_numpy_only(numpy_only)
    _WORKER_STATE.update(template=template, options=options, size=size)


def _pool_task(sample) -> SampleResult:
    s = _WORKER_STATE
    return process_sample(s["template"], sample, s["options"], s["size"])


def _mp_context():
    """``fork`` when the parent runs no other Python thread, else ``forkserver``
    on Linux; ``spawn`` elsewhere.

    ``fork`` starts workers in milliseconds, but forking a process that runs
    other threads (a Dask client, a web server, a test runner, a notebook
    kernel) can copy a held lock (the import lock, a logging lock) into the
    child, which then hangs. The fork server is a fresh single-threaded
    process with lfw preloaded.
    """
    if sys.platform.startswith("linux"):
        if threading.active_count() == 1:
            return multiprocessing.get_context("fork")
        ctx = multiprocessing.get_context("forkserver")
        ctx.set_forkserver_preload(["lfw.dataset.runner"])
        return ctx
    return multiprocessing.get_context("spawn")


def _run_pool(template, samples, options, size, workers, stop):
    with _one_cv2_thread():
        yield from _pool_results(template, samples, options, size, workers, stop)


def _pool_results(template, samples, options, size, workers, stop):
    window = 2 * workers
    ctx = _mp_context()
    forked = ctx.get_start_method() == "fork"
    small = _small_run(len(samples), workers)
    if forked and not small:
        jit.warm()  # load (or compile) the kernels once, here, for every forked worker
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=ctx, initializer=_init_worker,
                               initargs=(template, options, size, not forked, small,
                                         None if ctx.get_start_method() == "forkserver" else os.getpid()))
    pending = set()
    todo = iter(samples)
    try:
        for sample in todo:
            pending.add(pool.submit(_pool_task, sample))
            if len(pending) >= window:
                break
        while pending:
            done, pending = wait(pending, return_when=FIRST_COMPLETED)
            for fut in done:
                if fut.cancelled():
                    continue
                yield fut.result()
                if stop.is_set():  # let what is running finish; start nothing new
                    for queued in pending:
                        queued.cancel()
                    continue
                nxt = next(todo, None)
                if nxt is not None:
                    pending.add(pool.submit(_pool_task, nxt))
    finally:
        for fut in pending:
            fut.cancel()
        pool.shutdown(wait=True, cancel_futures=True)


def _dask_task(template, options, size, sample) -> SampleResult:
    import cv2
    cv2.setNumThreads(1)
    return process_sample(template, sample, options, size)


def connect(address: str, timeout: float | None = None):
    """A ``distributed.Client`` for ``address``; SchedulerError if unreachable
    within ``timeout`` seconds (default :data:`DASK_CONNECT_TIMEOUT`)."""
    timeout = DASK_CONNECT_TIMEOUT if timeout is None else timeout
    try:
        from distributed import Client
    except ImportError:
        raise SchedulerError("--scheduler needs Dask: pip install lfw[dask]") from None
    try:
        return Client(address, timeout=f"{timeout}s", set_as_default=False)
    except (OSError, TimeoutError, ValueError) as exc:
        raise SchedulerError(f"cannot reach the Dask scheduler at {address} within {timeout:g} s "
                             f"({type(exc).__name__}: {exc})") from None


def _run_dask(template, samples, options, size, address, stop):
    from distributed import as_completed

    client = connect(address)
    pending = []
    try:
        threads = max(1, sum(client.nthreads().values()))
        window = 4 * threads
        remote_template = client.scatter(template, broadcast=True, hash=False)
        todo = iter(samples)
        first = [next(todo) for _ in range(min(window, len(samples)))]
        pending = [client.submit(_dask_task, remote_template, options, size, s, pure=False) for s in first]
        queue = as_completed(pending, loop=client.loop)
        for fut in queue:
            result = fut.result()
            pending.remove(fut)
            yield result
            nxt = None if stop.is_set() else next(todo, None)
            if nxt is not None:
                new = client.submit(_dask_task, remote_template, options, size, nxt, pure=False)
                pending.append(new)
                queue.add(new)
    finally:
        if pending:
            client.cancel(pending)
        client.close()
