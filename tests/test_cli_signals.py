"""`solve run` under signals, in real processes: SIGINT and SIGTERM end the run with status
"failed: interrupted", a readable file and a message naming the time and the file (no bare
"Aborted!"); after SIGKILL, which nothing can catch, `solve summary` reports the run as
incomplete instead of running. The progress output into a pipe is lines, not redraws."""

import os
import shutil
import signal
import subprocess
import sys
from pathlib import Path

import pytest

from solver.results import read_results

KLINGEL = Path(__file__).resolve().parents[1] / "cases" / "validation" / "klingel.toml"
SOLVE = shutil.which("solve") or str(Path(sys.executable).parent / "solve")
#: Long enough to wait for the first compile of the kernels on a loaded machine.
START_TIMEOUT_S = 900


def _default_sigint():
    # A shell starts background jobs with SIGINT ignored, and Python keeps an ignored SIGINT
    # ignored: the run is given the default disposition a user's terminal gives it.
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _started_run(out):
    """A `solve run` of a long rig case, returned once it reports simulated time."""
    process = subprocess.Popen([SOLVE, "run", str(KLINGEL), "-o", str(out),
                                "--set", "case.duration_s=1000"],
                               stderr=subprocess.PIPE, stdout=subprocess.PIPE, text=True,
                               cwd=out.parent, preexec_fn=_default_sigint)
    lines = []
    for line in process.stderr:
        lines.append(line)
        if line.lstrip().startswith("t = "):
            return process, lines
    process.wait(timeout=60)
    pytest.fail("the run ended before reporting progress:\n" + "".join(lines))


@pytest.mark.slow
@pytest.mark.parametrize("signum", [signal.SIGINT, signal.SIGTERM])
def test_sigint_and_sigterm_keep_a_readable_interrupted_file(tmp_path, signum):
    out = tmp_path / "run.h5"
    process, lines = _started_run(out)
    assert not any("\r" in line for line in lines)  # lines into a pipe, no redraws
    process.send_signal(signum)
    stderr = "".join(lines) + process.stderr.read()
    assert process.wait(timeout=120) == 128 + signum, stderr
    assert "Aborted!" not in stderr
    assert f"partial results in {out}" in stderr and "interrupted at t = " in stderr
    results = read_results(out)
    assert results.status == "failed: interrupted"
    assert results.time.size > 1 and results.message.startswith("interrupted at t = ")


@pytest.mark.slow
def test_after_sigkill_summary_says_incomplete_not_running(tmp_path):
    out = tmp_path / "run.h5"
    process, _ = _started_run(out)
    for line in process.stderr:  # the next progress line: the file has been flushed since
        if line.lstrip().startswith("t = "):
            break
    os.kill(process.pid, signal.SIGKILL)
    process.wait(timeout=60)
    summary = subprocess.run([SOLVE, "summary", str(out)], capture_output=True, text=True)
    assert summary.returncode == 0, summary.stderr
    assert f"{out}: incomplete: the run stopped at t = " in summary.stdout
    results = read_results(out)
    assert results.time.size >= 1
    assert results.status == f"incomplete: the run stopped at t = {results.time[-1]:.4f} s"


@pytest.mark.slow
def test_a_run_that_crashes_is_recorded_as_failed_not_completed(tmp_path, monkeypatch):
    from solver.case import load_case
    from solver.dynamics.case import RunCase
    from solver.dynamics.run import execute, prepare_run

    prepared = prepare_run(load_case(KLINGEL, RunCase, ["case.duration_s=0.5"]).value)
    advance = prepared.integrator.advance
    calls = []

    def crash_on_the_second_stretch(n):
        if calls:
            raise RuntimeError("a bug")
        calls.append(n)
        return advance(n)

    monkeypatch.setattr(prepared.integrator, "advance", crash_on_the_second_stretch)
    with pytest.raises(RuntimeError, match="a bug"):
        execute(prepared, tmp_path / "crash.h5")
    results = read_results(tmp_path / "crash.h5")
    assert results.status == "failed: error"
    assert results.message.startswith("RuntimeError at t = ") and results.time.size >= 1
