"""Run sweep tasks: a supervised pool of spawned processes, or Ray.

A task is a plain dict ``{run_id, config, text, text_id, overrides, seed, die, analysis}``;
a worker runs ``hpct.load(config, overrides=overrides, seed=seed, text=text).run()`` (and,
with ``analysis``, the linear analysis of the same config): ``text`` is the config as read
when the sweep started, so the file may change or vanish meanwhile without changing a run;
``text_id`` names that text (its hash), so the local pool sends it to each worker once, not
with every task. A run returns an outcome dict
``{run_id, status, run_status, metrics, wall_time, error, detail, worker}``. The parent
process owns the store; workers never touch it. A worker that finishes a run is given its
next task before the parent records the outcome, so it never waits on the store.

The local pool does not use ``concurrent.futures``: there, one dead worker breaks the whole
pool. Here each worker is a spawned process with its own pipe, given one task at a time;
the parent waits on every pipe and every process sentinel, so a worker killed by SIGKILL
or a segfault fails only the run it held, and a fresh worker takes its place.

Test hook: if the environment variable ``HPCT_SWEEP_TEST_DIE`` is set to ``PATH=VALUE``
when a sweep starts, every run whose point has that value kills its own worker with the
signal named by ``HPCT_SWEEP_TEST_SIGNAL`` (default ``KILL``; e.g. ``SEGV``) before it
starts. The tests use it to check that a dying worker fails only its own run.
"""

from __future__ import annotations

import contextlib
import os
import signal
import socket
import time
import traceback
from collections import deque
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from typing import Any

from hpct.plain import plain
from hpct.sweep.errors import SweepError, option
from hpct.threads import THREAD_VARS

Task = dict[str, Any]
Outcome = dict[str, Any]
OnStart = Callable[[Task], None]
OnDone = Callable[[Task, Outcome], bool]  # returns False to stop the sweep

DIE_ENV = "HPCT_SWEEP_TEST_DIE"
SIGNAL_ENV = "HPCT_SWEEP_TEST_SIGNAL"
FAILED_RUN_STATUSES = ("diverged", "error")


# --------------------------------------------------------------------------- one run


def run_task(task: Task) -> Outcome:
    """Run one point in this process (a pool worker or a Ray worker)."""
    die = task.get("die")
    if die:
        os.kill(os.getpid(), getattr(signal, f"SIG{die}"))
        time.sleep(10.0)  # the signal is delivered before this returns
    worker = f"{socket.gethostname()}:{os.getpid()}"
    t0 = time.perf_counter()
    try:
        import hpct

        experiment = hpct.load(task["config"], overrides=list(task["overrides"]),
                               seed=task["seed"], text=task.get("text"))
        result = experiment.run()
        metrics = plain(dict(result.metrics))
        run_status = str(getattr(result, "status", metrics.get("status", "ok")))
        if task.get("analysis"):
            metrics["analysis"] = _analysis(task)
    except Exception as exc:  # a raising run fails that run only
        return {
            "run_id": task["run_id"], "status": "failed", "run_status": "error",
            "metrics": None, "wall_time": time.perf_counter() - t0,
            "error": f"{type(exc).__name__}: {_first_line(exc)}",
            "detail": traceback.format_exc(), "worker": worker,
        }
    wall = time.perf_counter() - t0
    failed = run_status in FAILED_RUN_STATUSES
    error = None
    if failed:
        reason = metrics.get("reason") or metrics.get("error") or ""
        at = metrics.get("sim_time")
        error = f"{run_status}" + (f" at t={at:.4g} s" if isinstance(at, int | float) else "")
        error += f": {reason}" if reason else ""
    return {
        "run_id": task["run_id"], "status": "failed" if failed else "ok",
        "run_status": run_status, "metrics": metrics, "wall_time": wall, "error": error,
        "detail": None, "worker": worker,
    }


def _analysis(task: Task) -> dict[str, Any]:
    """The linearised closed loop of the run's config: stability, dominant time constant
    (1/|Re| of the slowest eigenvalue) and slowest decay rate; ``error`` if not linear."""
    from hpct.analysis import AnalysisError, analyse

    try:
        a = analyse(task["config"], list(task["overrides"]), text=task.get("text"))
    except AnalysisError as exc:
        return {"error": _first_line(exc)}
    rates = [-z.real for z in a.eigenvalues]
    return {
        "stable": a.stable,
        "dominant_time_constant": a.dominant_time_constant,
        "slowest_rate": min(rates) if rates else None,
        "eigenvalues": [[z.real, z.imag] for z in a.eigenvalues],
    }


def _first_line(exc: BaseException) -> str:
    text = str(exc).strip()
    return text.splitlines()[0] if text else "(no message)"


def died_outcome(task: Task, run_status: str, error: str, worker: str | None) -> Outcome:
    return {
        "run_id": task["run_id"], "status": "failed", "run_status": run_status,
        "metrics": None, "wall_time": None, "error": error, "detail": None, "worker": worker,
    }


def exit_reason(code: int | None) -> str:
    """'worker killed by SIGKILL' / 'worker exited with code 3'."""
    if code is None:
        return "worker vanished"
    if code < 0:
        try:
            return f"worker killed by {signal.Signals(-code).name}"
        except ValueError:
            return f"worker killed by signal {-code}"
    return f"worker exited with code {code}"


def die_hook(point: dict[str, Any]) -> str | None:
    """The signal name a task must kill its worker with (test hook), or None."""
    spec = os.environ.get(DIE_ENV)
    if not spec:
        return None
    from hpct.sweep.axes import format_value

    path, _, value = spec.partition("=")
    if path.strip() in point and format_value(point[path.strip()]) == value.strip():
        name = os.environ.get(SIGNAL_ENV, "KILL").upper().removeprefix("SIG")
        if not hasattr(signal, f"SIG{name}"):
            raise SweepError(f"{SIGNAL_ENV}={name}: unknown signal", f"{SIGNAL_ENV}:1:1")
        return name
    return None


# --------------------------------------------------------------------------- local pool


def _worker_main(conn: Any) -> None:
    """Worker process: run tasks from the pipe until told to stop or the parent goes."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent decides on Ctrl-C
    _die_with_parent()
    _quiet_stdout()
    texts: dict[str, str] = {}  # text_id -> config text, as first sent
    while True:
        try:
            task = conn.recv()
        except (EOFError, OSError):
            return
        if task is None:
            return
        key = task.get("text_id")
        if key is not None:
            if "text" in task:
                texts = {key: task["text"]}  # one sweep's text at a time
            else:
                task = {**task, "text": texts[key]}
        outcome = run_task(task)
        try:
            conn.send(outcome)
        except (BrokenPipeError, OSError):
            return


def _quiet_stdout() -> None:
    """Engines print banners on stdout from C (pybullet's build time, argv[0]=); in a
    worker they would break the progress bar. Results go to the store, so stdout goes to
    /dev/null at the file-descriptor level; stderr stays for crash messages."""
    with contextlib.suppress(OSError):
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, 1)
        os.close(devnull)


def _die_with_parent() -> None:
    """On Linux, ask the kernel to SIGKILL this worker if the sweep process dies."""
    with contextlib.suppress(Exception):
        import ctypes

        libc = ctypes.CDLL("libc.so.6", use_errno=True)
        libc.prctl(1, signal.SIGKILL)  # PR_SET_PDEATHSIG
        if os.getppid() == 1:  # parent already gone
            os._exit(0)


@contextlib.contextmanager
def _single_threaded_env() -> Iterator[None]:
    """Children inherit the environment at start: cap numeric libraries at one thread."""
    saved = {k: os.environ.get(k) for k in THREAD_VARS}
    for k in THREAD_VARS:
        os.environ.setdefault(k, "1")
    try:
        yield
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


@dataclass(eq=False)
class _Worker:
    proc: Any
    conn: Any
    task: Task | None = None
    started: float = 0.0
    name: str = field(default="")
    text_id: str | None = None  # the config text this worker holds

    def send(self, task: Task) -> None:
        """Send a task, without its config text if the worker already holds it."""
        key = task.get("text_id")
        if key is not None and key == self.text_id:
            task = {k: v for k, v in task.items() if k != "text"}
        self.conn.send(task)
        if key is not None and "text" in task:
            self.text_id = key


class LocalExecutor:
    """``workers`` spawned processes, supervised; see the module docstring."""

    def __init__(self, workers: int = 1, *, timeout: float | None = None) -> None:
        if workers < 1:
            raise SweepError(f"must be >= 1, got {workers}", option("--workers"))
        self.workers = workers
        self.timeout = timeout
        import multiprocessing

        self.ctx = multiprocessing.get_context("spawn")

    def _spawn(self) -> _Worker:
        parent, child = self.ctx.Pipe(duplex=True)
        proc = self.ctx.Process(target=_worker_main, args=(child,), daemon=True,
                                name="hpct-sweep-worker")
        with _single_threaded_env():
            proc.start()
        child.close()
        return _Worker(proc, parent, name=f"{socket.gethostname()}:{proc.pid}")

    def run(self, tasks: list[Task] | deque[Task], on_start: OnStart, on_done: OnDone) -> bool:
        """Run every task; returns False if ``on_done`` asked to stop early. Given a deque,
        the pool works from it directly: ``on_done`` may append tasks to it (or remove
        tasks not yet started), which is how ``hpct tune`` feeds trial after trial to one
        pool. A fixed list's freed workers get their next task before the outcomes are
        recorded (failed ones aside); a deque's outcomes are recorded first, since
        ``on_done`` may take back the task that would go next (a trial stopped early)."""
        from multiprocessing.connection import wait

        pending = tasks if isinstance(tasks, deque) else deque(tasks)
        fed = pending is tasks
        finished: list[tuple[Task, Outcome]] = []  # collected; recorded after refilling
        idle: list[_Worker] = []
        busy: list[_Worker] = []
        alive: list[_Worker] = []
        go_on = True
        try:
            while go_on and (pending or busy or finished):
                if fed or any(o["status"] != "ok" for _, o in finished):  # may stop it:
                    go_on = _record(finished, on_done)  # recorded before anything starts
                    if not go_on:
                        break
                self._dispatch(pending, idle, busy, alive, on_start)
                if finished:
                    go_on = _record(finished, on_done)  # the freed workers have their next task
                    if go_on:  # on_done may have queued more (hpct tune): start them too
                        self._dispatch(pending, idle, busy, alive, on_start)
                if not go_on or not busy:
                    continue
                waitables = [w.conn for w in busy] + [w.proc.sentinel for w in busy]
                ready = set(wait(waitables, timeout=self._wait_timeout(busy)))
                for w in list(busy):
                    result = self._collect(w, ready)
                    if result is None:
                        continue
                    held, w.task = w.task, None
                    busy.remove(w)
                    if w.proc.is_alive() and result["run_status"] not in ("died", "timeout"):
                        idle.append(w)
                    else:
                        self._discard(w, alive)
                    assert held is not None
                    finished.append((held, result))
        finally:
            for w in alive:
                if w.task is not None or not go_on:
                    w.proc.kill()
                else:
                    with contextlib.suppress(BrokenPipeError, OSError):
                        w.conn.send(None)
            for w in alive:
                w.proc.join(timeout=5.0)
                if w.proc.is_alive():
                    w.proc.kill()
                    w.proc.join()
                w.conn.close()
        return go_on

    def _dispatch(self, pending: deque[Task], idle: list[_Worker], busy: list[_Worker],
                  alive: list[_Worker], on_start: OnStart) -> None:
        """Hand pending tasks to idle workers, spawning up to ``workers`` of them."""
        while pending and (idle or len(alive) < self.workers):
            w = idle.pop() if idle else self._spawn()
            if w not in alive:
                alive.append(w)
            task = pending.popleft()
            try:
                w.send(task)
            except (BrokenPipeError, OSError):
                self._discard(w, alive)
                pending.appendleft(task)
                continue
            w.task, w.started = task, time.time()
            busy.append(w)
            on_start(task)

    def _wait_timeout(self, busy: list[_Worker]) -> float:
        if not self.timeout or not busy:
            return 1.0
        left = min(w.started + self.timeout - time.time() for w in busy)
        return max(0.01, min(1.0, left))

    def _collect(self, w: _Worker, ready: set[Any]) -> Outcome | None:
        """The outcome of ``w``'s task if it finished, died or timed out; else None."""
        assert w.task is not None
        if w.conn in ready or w.proc.sentinel in ready:
            try:
                if w.conn.poll():
                    return w.conn.recv()
            except (EOFError, OSError):
                pass
            w.proc.join(timeout=5.0)
            if w.proc.is_alive():  # pipe closed but process still there: stop it
                w.proc.kill()
                w.proc.join()
            return died_outcome(w.task, "died", exit_reason(w.proc.exitcode), w.name)
        if self.timeout and time.time() - w.started > self.timeout:
            w.proc.kill()
            w.proc.join()
            return died_outcome(w.task, "timeout", f"timed out after {self.timeout:g} s",
                                w.name)
        return None

    @staticmethod
    def _discard(w: _Worker, alive: list[_Worker]) -> None:
        if w.proc.is_alive():
            w.proc.kill()
        w.proc.join()
        w.conn.close()
        if w in alive:
            alive.remove(w)


def _record(finished: list[tuple[Task, Outcome]], on_done: OnDone) -> bool:
    """Hand each collected outcome to ``on_done`` (and forget it); False if one asked to
    stop."""
    go_on = True
    for task, outcome in finished:
        go_on = on_done(task, outcome) and go_on
    finished.clear()
    return go_on


# --------------------------------------------------------------------------- ray


class RayExecutor:
    """Tasks as Ray remote calls (no retries), at most ``workers`` in flight.

    With ``address`` it joins that cluster (``auto`` finds a local one); otherwise it
    starts a private local Ray with ``workers`` CPUs and shuts it down afterwards.
    """

    def __init__(self, workers: int | None = None, *, address: str | None = None,
                 timeout: float | None = None) -> None:
        try:
            import ray  # noqa: F401
        except ImportError:
            raise SweepError(
                "the ray executor needs Ray: install the extra, pip install 'hpct[ray]'",
                option("--executor")) from None
        if workers is not None and workers < 1:
            raise SweepError(f"must be >= 1, got {workers}", option("--workers"))
        self.workers = workers
        self.address = address
        self.timeout = timeout

    def run(self, tasks: list[Task] | deque[Task], on_start: OnStart, on_done: OnDone) -> bool:
        """As :meth:`LocalExecutor.run` (a deque is worked from directly)."""
        import ray

        started_here = not ray.is_initialized()
        if started_here:
            kwargs: dict[str, Any] = {"include_dashboard": False, "log_to_driver": False,
                                      "logging_level": "ERROR"}
            if self.address:
                _probe(self.address)
                kwargs["address"] = self.address
            else:  # "local": a new private instance even if a cluster runs on this host
                kwargs["address"] = "local"
                kwargs["num_cpus"] = self.workers or os.cpu_count() or 1
            try:
                ray.init(**kwargs)
            except Exception as exc:
                raise SweepError(f"cannot start or reach Ray: {_first_line(exc)}",
                                 option("--address" if self.address else "--executor")) from None
        try:
            limit = self.workers or max(1, int(ray.cluster_resources().get("CPU", 1)))
            remote = ray.remote(num_cpus=1, max_retries=0)(run_task)
            pending = tasks if isinstance(tasks, deque) else deque(tasks)
            inflight: dict[Any, tuple[Task, float]] = {}
            go_on = True
            while go_on and (pending or inflight):
                while pending and len(inflight) < limit:
                    task = pending.popleft()
                    inflight[remote.remote(task)] = (task, time.time())
                    on_start(task)
                ready, _ = ray.wait(list(inflight), num_returns=1, timeout=0.5)
                done: list[tuple[Task, Outcome]] = []
                for ref in ready:
                    task, _t0 = inflight.pop(ref)
                    done.append((task, self._get(ray, ref, task)))
                if self.timeout:
                    now = time.time()
                    for ref, (task, t0) in list(inflight.items()):
                        if now - t0 > self.timeout:
                            ray.cancel(ref, force=True)
                            del inflight[ref]
                            done.append((task, died_outcome(
                                task, "timeout", f"timed out after {self.timeout:g} s", None)))
                for task, outcome in done:
                    if go_on and not on_done(task, outcome):
                        go_on = False
            for ref in inflight:
                ray.cancel(ref, force=True)
            return go_on
        finally:
            if started_here:
                ray.shutdown()

    @staticmethod
    def _get(ray: Any, ref: Any, task: Task) -> Outcome:
        try:
            return ray.get(ref)
        except ray.exceptions.WorkerCrashedError as exc:
            return died_outcome(task, "died", f"ray worker died: {_first_line(exc)}", None)
        except ray.exceptions.RayError as exc:
            return died_outcome(task, "died", f"ray: {type(exc).__name__}: {_first_line(exc)}",
                                None)


def _probe(address: str, timeout: float = 5.0) -> None:
    """Fail fast on a ``host:port`` nobody listens on (Ray itself retries for minutes)."""
    host, sep, port = address.rpartition(":")
    if not sep or "://" in address or not port.isdigit():
        return
    try:
        socket.create_connection((host or "127.0.0.1", int(port)), timeout=timeout).close()
    except OSError as exc:
        raise SweepError(f"no Ray cluster at {address}: {exc.strerror or exc}",
                         option("--address")) from None


def make_executor(kind: str, workers: int | None, *, address: str | None = None,
                  timeout: float | None = None) -> LocalExecutor | RayExecutor:
    if kind == "local":
        if address:
            raise SweepError("--address is only for --executor ray", option("--address"))
        return LocalExecutor(1 if workers is None else workers, timeout=timeout)
    if kind == "ray":
        return RayExecutor(workers, address=address, timeout=timeout)
    raise SweepError(f"unknown executor {kind!r} (use local or ray)", option("--executor"))
