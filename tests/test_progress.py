"""The progress of `solve run` (solver/dynamics/progress.py): the bar is full at 100 % even
when the simulated time ends a rounding short of the duration; into a pipe or a file it
prints lines, on a terminal it redraws one; the compile of the kernels is announced as such
(not as "0.0 % real-time factor nan") with its progress, counted in the kernel cache."""

import io
import threading
import time

from solver.dynamics import progress
from solver.dynamics.progress import BAR_MARKS, RunProgress


class Terminal(io.StringIO):
    def isatty(self):
        return True


def test_the_bar_is_full_at_the_end_of_the_run():
    stream = io.StringIO()
    bar = RunProgress(0.8, True, stream)
    bar.started(0.0)
    bar.update(0.1 * 8 - 1e-12, 1.0, force=True)  # 0.7999999999999999 s of 0.8 s
    assert f"[{'#' * BAR_MARKS}] 100.0 %" in stream.getvalue()


def test_lines_into_a_pipe_redraws_on_a_terminal():
    pipe, terminal = io.StringIO(), Terminal()
    for stream in (pipe, terminal):
        bar = RunProgress(1.0, True, stream)
        bar.started(0.0)
        bar.update(0.5, 0.5, force=True)
        bar.update(1.0, 1.0, force=True)
        bar.done()
    assert "\r" not in pipe.getvalue() and pipe.getvalue().count("\n") == 2
    assert terminal.getvalue().count("\r") == 2 and terminal.getvalue().endswith("\n")


def test_no_progress_before_the_first_interval_and_none_when_quiet():
    stream = io.StringIO()
    RunProgress(1.0, True, stream).update(0.0, 0.0, force=True)  # still starting up
    RunProgress(1.0, False, stream).update(0.5, 0.5, force=True)
    bar = RunProgress(1.0, True, stream)
    bar.started(0.01)
    bar.update(0.01, 0.01)  # no simulated time since the start: no "real-time factor nan"
    assert stream.getvalue() == ""


def test_the_compile_is_announced_with_the_kernels_compiled(tmp_path, monkeypatch):
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(tmp_path))
    monkeypatch.setattr(progress, "LINE_INTERVAL_S", 0.0)
    stream = io.StringIO()
    bar = RunProgress(1.0, True, stream)
    bar.starting()

    def compile_kernels():  # what numba does: one index file per kernel compiled
        for k in range(3):
            (tmp_path / f"kernel{k}.nbi").write_text("")
            time.sleep(0.8)

    worker = threading.Thread(target=compile_kernels)
    worker.start()
    worker.join()
    time.sleep(1.2)
    bar.started(0.1)
    text = stream.getvalue()
    assert "compiling the kernels (first run only, 1 to 4 minutes): " in text
    assert "3 kernels" in text and "nan" not in text
    record = progress.compile_record(tmp_path)
    assert record["kernels"] == 3 and record["seconds"] >= 0
    # the next compile (after an edit of the sources) gives its estimate from the record
    stream = io.StringIO()
    bar = RunProgress(1.0, True, stream)
    bar.starting()
    (tmp_path / "kernel3.nbi").write_text("")
    time.sleep(1.5)
    bar.started(0.1)
    assert f"about {record['seconds']} s): 1 of about 3 kernels" in stream.getvalue()


def test_study_progress_reads_the_workers_progress_files(tmp_path):
    """A study's line on its runs in progress comes from the files its workers write
    (solver.dynamics.progress.ProgressFile), which are gone once a run ends."""
    from solver.dynamics.progress import ProgressFile
    from solver.study.run import RunProgress as StudyProgress, progress_path

    results = {name: tmp_path / f"{name}.h5" for name in ("a", "b", "c")}
    first, second = (ProgressFile(progress_path(results[n]), 12.0, interval_s=0.0) for n in "ab")
    first.starting()
    second.started(0.5)
    second.update(6.0, 0.5)
    stream = io.StringIO()
    study = StudyProgress(stream, interval_s=0.0)  # no watcher thread: lines on demand
    study.started(0, 3, results)
    line = study.in_progress()
    assert "a starting" in line and "b 50 % (6.0 of 12 s)" in line and "0/3 done" in line
    assert "min left" not in line  # no rate yet: the first line sets where it is taken from
    second.update(9.0, 0.75)
    assert "min left" in study.in_progress()
    second.done()
    assert not progress_path(results["b"]).exists()
    study.ended("b", {"status": "completed", "wall_s": 1.0})
    assert "b " not in study.in_progress() and "1/3 done" in study.in_progress()
