"""Progress of `solve run` on stderr: the kernel compile of a first run, then the simulated time.

On a terminal one line is redrawn (``\\r``); into a file or a pipe (a log, CI) a line is
printed every ``LINE_INTERVAL_S`` instead, so the log holds readable lines. The first run
after installing or editing the sources compiles the numba kernels (1 to 4 minutes); numba
writes one index file (``*.nbi``) to the cache folder per kernel compiled, so counting them
shows the compile's progress, and the compile's duration and kernel count are kept there
(``compile.json``, carried over to the next cache folder by solver._compiled_cache) for the
estimate of the next one.
"""

from __future__ import annotations

import json
import math
import os
import sys
import threading
import time as wallclock
from pathlib import Path

from solver._compiled_cache import COMPILE_RECORD

#: Seconds between progress lines when stderr is not a terminal, and between redraws on one.
LINE_INTERVAL_S = 5.0
REDRAW_S = 0.5
#: Marks of the bar at 100 %.
BAR_MARKS = 30


def bar_text(t, total_s, fraction, rtf) -> str:
    """The progress text: simulated time, a bar of BAR_MARKS marks, percent, real-time
    factor (wall s per simulated s)."""
    marks = int(BAR_MARKS * fraction + 1e-9)  # all marks at fraction 1 despite rounding
    factor = f"{rtf:7.2f}" if math.isfinite(rtf) else f"{'-':>7}"
    return (f"t = {t:8.4f} / {total_s:g} s [{'#' * marks:<{BAR_MARKS}}] {100 * fraction:5.1f} %"
            f"  real-time factor {factor}")


def cache_folder():
    """The folder numba writes compiled kernels to (NUMBA_CACHE_DIR), None if unset."""
    folder = os.environ.get("NUMBA_CACHE_DIR")
    return Path(folder) if folder else None


def kernels_in(folder) -> int:
    """Number of compiled kernels in the cache ``folder`` (its index files)."""
    return sum(1 for _ in folder.rglob("*.nbi")) if folder and folder.is_dir() else 0


def compile_record(folder) -> dict:
    """{"seconds", "kernels"} of the last full compile, {} when none is known."""
    try:
        return json.loads((folder / COMPILE_RECORD).read_text())
    except (OSError, TypeError, ValueError):
        return {}


class RunProgress:
    """Progress of one run on ``stream`` (stderr); silent when not ``enabled``."""

    def __init__(self, total_s, enabled, stream=None):
        self.total, self.enabled = total_s, enabled
        self.stream = stream or sys.stderr
        self.terminal = self.stream.isatty()
        self.start = self.t0 = None
        self.last = -1e9
        self._ticker = None
        self._stop = threading.Event()

    # the start-up: set-up and the first output interval, which compile the kernels

    def starting(self):
        """Watch the kernel cache from now until `started` (a background thread)."""
        folder = cache_folder()
        if not self.enabled or folder is None:
            return
        self._ticker = threading.Thread(target=self._watch_compile, daemon=True,
                                        args=(folder, wallclock.perf_counter(),
                                              kernels_in(folder)))
        self._ticker.start()

    def _watch_compile(self, folder, begin, before):
        record = compile_record(folder)
        estimate = (f"about {record['seconds']:.0f} s" if "seconds" in record
                    else "1 to 4 minutes")
        shown, last_line = False, -1e9
        while not self._stop.wait(1.0):
            compiled = kernels_in(folder) - before
            now = wallclock.perf_counter()
            if (compiled == 0 and not shown) or (not self.terminal
                                                 and now - last_line < LINE_INTERVAL_S):
                continue
            shown, last_line = True, now
            of = f" of about {record['kernels']}" if "kernels" in record else ""
            self._write(f"compiling the kernels (first run only, {estimate}): {compiled}{of} "
                        f"kernels, {now - begin:.0f} s", redraw=True)
        compiled = kernels_in(folder) - before
        if shown:
            self._end_line()
        if compiled and compiled == kernels_in(folder):  # a full compile: keep its figures
            seconds = wallclock.perf_counter() - begin
            try:
                (folder / COMPILE_RECORD).write_text(json.dumps({"seconds": round(seconds),
                                                                 "kernels": compiled}))
            except OSError:
                pass

    def stop_watching(self):
        """End the start-up's compile watch (`starting`), if any."""
        if self._ticker is not None:
            self._stop.set()
            self._ticker.join()
            self._ticker = None

    def started(self, t):
        """The first output interval is done: the real-time factor is measured from here."""
        self.stop_watching()
        self.start, self.t0 = wallclock.perf_counter(), t

    # the run

    def update(self, t, fraction, force=False):
        """Show simulated time ``t`` (s), ``fraction`` of the run done."""
        now = wallclock.perf_counter()
        interval = REDRAW_S if self.terminal else LINE_INTERVAL_S
        if not self.enabled or self.start is None or (
                not force and (now - self.last < interval or t <= self.t0)):
            return
        self.last = now
        rtf = (now - self.start) / (t - self.t0) if t > self.t0 else float("nan")
        self._write(bar_text(t, self.total, fraction, rtf), redraw=True)

    def done(self):
        if self.enabled and self.start is not None:
            self._end_line()

    def _write(self, text, redraw=False):
        if not self.enabled:
            return
        if self.terminal and redraw:
            self.stream.write(f"\r  {text}")
        else:
            self.stream.write(f"  {text}\n")
        self.stream.flush()

    def _end_line(self):
        if self.terminal:
            self.stream.write("\n")
            self.stream.flush()


class ProgressFile:
    """Progress of a run written to a small JSON file instead of a terminal: a study runs its
    runs in other processes (or on other machines), and its own progress lines read these.

    The file, rewritten (atomically) at most every ``interval_s``, holds {"t_s", "total_s",
    "fraction", "stage"} with stage "starting" (set-up, settling and the first output
    interval, with any compile) or "running"; it is removed when the run ends. Same methods
    as RunProgress, so `solver.dynamics.run.run_case` takes either.
    """

    def __init__(self, path, total_s, interval_s=2.0):
        self.path, self.total, self.interval = Path(path), total_s, interval_s
        self.last = -1e9

    def _write(self, t, fraction, stage):
        temporary = self.path.with_name(self.path.name + ".tmp")
        temporary.write_text(json.dumps({"t_s": t, "total_s": self.total,
                                         "fraction": fraction, "stage": stage}))
        os.replace(temporary, self.path)

    def starting(self):
        self._write(0.0, 0.0, "starting")

    def stop_watching(self):
        pass

    def started(self, t):
        self._write(t, t / self.total if self.total else 0.0, "running")

    def update(self, t, fraction, force=False):
        now = wallclock.perf_counter()
        if force or now - self.last >= self.interval:
            self.last = now
            self._write(t, fraction, "running")

    def done(self):
        self.path.unlink(missing_ok=True)


def read_progress_file(path) -> dict | None:
    """The contents of a ProgressFile, None when it is missing or being replaced."""
    try:
        return json.loads(Path(path).read_text())
    except (OSError, ValueError):
        return None


def progress_reporter(progress, total_s):
    """The progress object of a run: ``progress`` True or False for a RunProgress on
    stderr (shown or not), else ``progress`` itself (a RunProgress or ProgressFile)."""
    return RunProgress(total_s, progress) if isinstance(progress, bool) else progress

