"""Running a study's runs in local worker processes or on a Dask distributed cluster.

``run_study(planned, directory, jobs=None, scheduler=None, progress=None, study=None)``
runs every planned run that is not already done (see solver.study.index.already_done),
records each outcome in ``directory/study.json`` as it arrives and returns the index. A run
writes ``<results>.partial`` and renames it when it ends, so a results file under its final
name is always a run that ended; a failed run is recorded with its message and the others
go on. SIGTERM is handled like Ctrl-C: the index says which runs did not end, and running
the same study again does only those.
"""

from __future__ import annotations

import os
import signal
import sys
import threading
import time as wallclock
from concurrent.futures import ProcessPoolExecutor, as_completed
from contextlib import closing
from multiprocessing import get_context
from pathlib import Path

from solver.dynamics.progress import ProgressFile, read_progress_file
from solver.study.index import already_done, read_index, write_index


def execute_run(task: dict) -> dict:
    """Run one planned run (``PlannedRun.task``) in this process; its outcome as plain
    values {"status", "message", "wall_s", "t_end_s", "startup_wall_s" (the first output
    interval, with the compile), "real_time_factor" (wall s per simulated s after it)}. Exceptions become a failed status
    so that one bad run does not stop the others."""
    from solver.case import load_case
    from solver.dynamics.case import RunCase
    from solver.dynamics.run import run_case

    final = Path(task["results"])
    partial = final.with_name(final.name + ".partial")
    start = wallclock.perf_counter()
    try:
        final.parent.mkdir(parents=True, exist_ok=True)
        loaded = load_case(task["case_file"], RunCase, task["overrides"])
        outcome = run_case(loaded, partial,
                           progress=ProgressFile(progress_path(final), loaded.value.case.duration_s))
    except Exception as exc:  # recorded in the index, the study goes on
        progress_path(final).unlink(missing_ok=True)
        return {"status": f"failed: {type(exc).__name__}", "message": str(exc),
                "wall_s": wallclock.perf_counter() - start, "t_end_s": None}
    os.replace(partial, final)
    return {"status": outcome.status, "message": outcome.message, "wall_s": outcome.wall_s,
            "t_end_s": outcome.t_end, "startup_wall_s": outcome.startup_wall_s,
            "real_time_factor": outcome.real_time_factor}


def progress_path(results) -> Path:
    """The ProgressFile of the run whose results file is ``results`` (beside it)."""
    results = Path(results)
    return results.with_name(results.name + ".progress")


class RunProgress:
    """Progress over the runs of a study, in lines (not redraws, so a log file reads the
    same): one per run that ends, with a bar of the runs done and the time elapsed, and
    every ``interval_s`` one on the runs in progress (their workers' ProgressFile) with an
    estimate of the time left."""

    WIDTH = 30

    def __init__(self, stream=None, interval_s=30.0):
        self.total, self.done, self.failed = 0, 0, 0
        self.stream = stream or sys.stderr
        self.start = wallclock.perf_counter()
        self.interval = interval_s
        self.running: dict[str, Path] = {}
        self._lock = threading.Lock()
        self._stop = threading.Event()
        self._ticker = None
        self._rate_from = None  # (time, runs' worth of work done) of the first line

    def started(self, kept: int, total: int, results: dict | None = None) -> None:
        """``total`` runs to do after ``kept`` found done; ``results``: name -> results path
        of each run to do, whose progress files are watched."""
        self.total = total
        self._line(f"{kept} run(s) already done; running {total}")
        self.running = {name: progress_path(path) for name, path in (results or {}).items()}
        if self.running and self.interval > 0:
            self._ticker = threading.Thread(target=self._watch, daemon=True)
            self._ticker.start()

    def ended(self, name: str, outcome: dict) -> None:
        self.done += 1
        self.failed += not outcome["status"].startswith(("completed", "stopped"))
        self.running.pop(name, None)
        filled = self.WIDTH * self.done // max(self.total, 1)
        failed = f", {self.failed} failed" if self.failed else ""
        self._line(f"[{'#' * filled:<{self.WIDTH}}] {self.done}/{self.total} runs{failed}, "
                   f"{self._elapsed():.0f} s: {name} {outcome['status']} in "
                   f"{outcome['wall_s']:.1f} s")

    def close(self) -> None:
        """Stop the line on the runs in progress."""
        self._stop.set()
        if self._ticker is not None:
            self._ticker.join()

    def in_progress(self) -> str | None:
        """The line on the runs in progress, None when no worker has reported yet."""
        shown, work = [], float(self.done)
        for name, path in list(self.running.items()):
            state = read_progress_file(path)
            if state is None:
                continue
            work += state["fraction"]
            shown.append(f"{name} {state['stage']}" if state["stage"] == "starting" else
                         f"{name} {100 * state['fraction']:.0f} % "
                         f"({state['t_s']:.1f} of {state['total_s']:g} s)")
        if not shown:
            return None
        # the rate from the first line with work done on: the start-up (a compile) is not
        # what the remaining runs take
        now = wallclock.perf_counter()
        if self._rate_from is None:
            self._rate_from = (now, work)
        since, work_then = self._rate_from
        left = (f", about {(now - since) * (self.total - work) / (work - work_then) / 60:.0f} "
                "min left" if work - work_then > 0.02 else "")
        return f"running {', '.join(shown)}; {self.done}/{self.total} done{left}"

    def _watch(self):
        while not self._stop.wait(self.interval):
            line = self.in_progress()
            if line is not None:
                self._line(line)

    def _elapsed(self) -> float:
        return wallclock.perf_counter() - self.start

    def _line(self, text: str) -> None:
        with self._lock:
            self.stream.write(text + "\n")
            self.stream.flush()


def _entry(planned, outcome: dict | None) -> dict:
    entry = {"name": planned.name, "case": planned.case, "case_file": planned.case_file,
             "model": planned.model, "seed": planned.seed, "status": "pending",
             "message": "", "results": planned.results, "wall_s": None,
             "t_end_s": None, "startup_wall_s": None, "real_time_factor": None,
             "fingerprint": planned.fingerprint}
    if outcome is not None:
        entry.update({key: outcome.get(key) for key in
                      ("status", "message", "wall_s", "t_end_s", "startup_wall_s",
                       "real_time_factor")})
    return entry


def _local(tasks: dict, jobs: int):
    """(name, outcome) of each task as it ends, run in ``jobs`` spawned processes."""
    executor = ProcessPoolExecutor(max_workers=jobs, mp_context=get_context("spawn"))
    try:
        futures = {executor.submit(execute_run, task): name for name, task in tasks.items()}
        for future in as_completed(futures):
            try:
                outcome = future.result()
            except Exception as exc:  # the worker process died (killed, out of memory)
                outcome = {"status": f"failed: {type(exc).__name__}", "message": str(exc),
                           "wall_s": 0.0, "t_end_s": None}
            yield futures[future], outcome
    finally:
        # on an interrupt the workers must not go on writing: stop them (the executor has
        # no public way to end a running task)
        for process in list(getattr(executor, "_processes", {}).values()):
            process.terminate()
        executor.shutdown(wait=True, cancel_futures=True)


def _distributed(tasks: dict, scheduler: str):
    """(name, outcome) of each task as it ends, run on the Dask scheduler at ``scheduler``."""
    from distributed import Client
    from distributed import as_completed as dask_completed

    with Client(scheduler) as client:  # as_completed looks for the default client
        futures = {client.submit(execute_run, task, pure=False,
                                 key=f"solve-study-{name}-{task['fingerprint'][:16]}"): name
                   for name, task in tasks.items()}
        try:
            for future in dask_completed(list(futures)):
                try:
                    outcome = future.result()
                except Exception as exc:  # the worker died (KilledWorker) or was lost
                    outcome = {"status": f"failed: {type(exc).__name__}",
                               "message": str(exc), "wall_s": 0.0, "t_end_s": None}
                yield futures[future], outcome
        finally:
            client.cancel(list(futures))


def _raise_interrupt(signum, frame):
    raise KeyboardInterrupt


def run_study(planned, directory, jobs=None, scheduler=None, progress=None, study=None):
    """Run the planned runs not already done; the index (also written to study.json).

    jobs: local worker processes (default: the number of cores); scheduler: address of a
    Dask scheduler (tcp://host:port) to run on instead (its workers must see the same
    files under the same paths); progress: a RunProgress-like object or None; study: the
    description stored under "study" in the index.
    """
    directory = Path(directory)
    (directory / "runs").mkdir(parents=True, exist_ok=True)
    try:
        previous = {e["name"]: e for e in read_index(directory)["runs"]}
    except Exception:  # a missing or unreadable index: everything is redone
        previous = {}
    entries = {}
    tasks = {}
    for run in planned:
        if already_done(previous.get(run.name), run, directory):
            entries[run.name] = previous[run.name]
        else:
            entries[run.name] = _entry(run, None)
            tasks[run.name] = run.task(directory)
    index = {"study": study or {}, "runs": list(entries.values())}
    write_index(directory, index)
    if progress is not None:
        progress.started(len(planned) - len(tasks), len(tasks),
                         {name: task["results"] for name, task in tasks.items()})
    if not tasks:
        return index
    by_name = {run.name: run for run in planned}
    main_thread = threading.current_thread() is threading.main_thread()
    old_handler = signal.signal(signal.SIGTERM, _raise_interrupt) if main_thread else None
    try:
        ended = _distributed(tasks, scheduler) if scheduler else \
            _local(tasks, jobs or os.cpu_count() or 1)
        with closing(ended):
            for name, outcome in ended:
                entries[name] = _entry(by_name[name], outcome)
                index["runs"] = list(entries.values())
                write_index(directory, index)
                if progress is not None:
                    progress.ended(name, outcome)
    except KeyboardInterrupt:
        for name in tasks:
            if entries[name]["status"] == "pending":
                entries[name]["status"] = "failed: interrupted"
                entries[name]["message"] = "the study was interrupted before this run ended"
        index["runs"] = list(entries.values())
        write_index(directory, index)
        raise
    finally:
        if progress is not None:
            progress.close()
        if main_thread:
            signal.signal(signal.SIGTERM, old_handler)
    return index
