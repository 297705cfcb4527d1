"""`solve study` and the study report: the plan (models, seeds, fingerprints), a reduced
study (0.3 s runs of the paper's cases) killed midway and resumed, the same study on a
dask.distributed LocalCluster giving bit-identical results, and each of the paper's
findings in report.json recomputed from the run files with h5py alone."""

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import h5py
import numpy as np
import pytest
from click.testing import CliRunner

from solver.case import load_case
from solver.cli import main
from solver.dynamics.case import RunCase
from flexwheelset.errors import InputError
from solver.study import plan_study, read_index, run_study
from solver.study.findings import FINDINGS, Spread, verdict

ROOT = Path(__file__).resolve().parents[1]
PAPER = ROOT / "cases" / "paper"
SHORT = ["case.duration_s=0.3"]
FIRST = [PAPER / "case1-1.toml", PAPER / "case2-1.toml"]
MORE = [PAPER / "case1-6.toml", PAPER / "case2-4.toml"]
MODELS = "rigid,flexible"


# ---- the paper's run length and the plan ------------------------------------------------

@pytest.mark.parametrize("case", sorted(PAPER.glob("case*.toml")), ids=lambda p: p.stem)
def test_paper_cases_run_12_s(case):
    """The paper's figures end at 11.90 .. 11.98 s: every full case runs 12 s."""
    assert load_case(case, RunCase).value.case.duration_s == 12.0
    assert load_case(case, RunCase, SHORT).value.case.duration_s == 0.3


def test_plan_models_and_seeds():
    planned, notes = plan_study(FIRST, ["rigid"], overrides=SHORT, seeds=3)
    names = [run.name for run in planned]
    # the random track (case 1) three times with seeds 2024, 2025, 2026; the short wave once
    assert names == ["case1-1-rigid-seed2024", "case1-1-rigid-seed2025",
                     "case1-1-rigid-seed2026", "case2-1-rigid"]
    assert "track.irregularities[0].seed=2025" in planned[1].overrides
    assert len({run.fingerprint for run in planned}) == 4
    assert planned[3].results == "runs/case2-1-rigid.h5" and not notes
    again, _ = plan_study(FIRST, ["rigid"], overrides=SHORT, seeds=3)
    assert [r.fingerprint for r in again] == [r.fingerprint for r in planned]
    longer, _ = plan_study(FIRST, ["rigid"], overrides=["case.duration_s=0.4"], seeds=3)
    assert not {r.fingerprint for r in longer} & {r.fingerprint for r in planned}


def test_plan_rejects_unknown_models_and_filters_the_default():
    with pytest.raises(InputError, match="nonsense: not a wheelset model"):
        plan_study(FIRST, ["rigid", "nonsense"])
    from solver.study import DEFAULT_MODELS, known_models
    from solver.study.plan import choose_models
    models, notes = choose_models(None)
    assert models == tuple(m for m in DEFAULT_MODELS if m in known_models())
    assert len(notes) == len(DEFAULT_MODELS) - len(models)
    # without a body file a flexible model is a clear error of the case, before any run
    if "flexible" in known_models():
        with pytest.raises(InputError, match="needs a body file"):
            plan_study(FIRST[1:], ["flexible"], overrides=SHORT)
    with pytest.raises(InputError, match="same name"):
        plan_study([PAPER / "case1-1.toml", ROOT / "cases" / "examples" / "base.toml",
                    PAPER / "base.toml"], ["rigid"])


def test_verdict_rule():
    """The rule of solver.study.findings on hand-made checks."""
    yes, no = {"holds": True, "points": True}, {"holds": False, "points": False}
    leaning = {"holds": False, "points": True}
    assert verdict([yes, yes]) == "reproduced"
    assert verdict([yes, no]) == "partly" and verdict([leaning]) == "partly"
    assert verdict([no, no]) == "not reproduced" and verdict([]) == "not measured"
    # 95 % prediction interval of one more of n = 3 values: mean +- t(0.975, 2) s sqrt(4/3)
    spread = Spread.of([0.8, 0.9, 1.0])
    assert spread.mean == pytest.approx(0.9)
    assert spread.high - spread.mean == pytest.approx(4.302653 * 0.1 * np.sqrt(4 / 3), rel=1e-6)


# ---- a reduced study: killed and resumed, local against Dask ----------------------------

def study_command(out, body, cases=FIRST, jobs=1):
    return [sys.executable, "-c", "from solver.cli import main; main()", "study",
            *map(str, cases), "-o", str(out), "--models", MODELS, "--body", str(body),
            "--set", SHORT[0], "--jobs", str(jobs)]


@pytest.fixture(scope="module")
def local_study(tmp_path_factory, body_file):
    """The study run in a subprocess, SIGKILLed (with its workers) once its first run has
    ended, then the same command again: (directory, first run's name, its file's stat
    before the rerun, the rerun's stderr)."""
    out = tmp_path_factory.mktemp("local")
    process = subprocess.Popen(study_command(out, body_file), start_new_session=True,
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    first, deadline = None, time.monotonic() + 3600  # a first run compiles
    try:
        while first is None and time.monotonic() < deadline and process.poll() is None:
            time.sleep(0.5)
            try:
                runs = read_index(out)["runs"]
            except InputError:  # not written yet (or being replaced)
                continue
            first = next((r for r in runs if r["status"] == "completed"), None)
    finally:
        os.killpg(process.pid, signal.SIGKILL)
        process.wait()
    assert first is not None, "no run ended in time"
    statuses = [r["status"] for r in read_index(out)["runs"]]
    assert statuses.count("completed") < len(statuses), "the study ended before the kill"
    before = os.stat(out / first["results"])
    rerun = subprocess.run(study_command(out, body_file), capture_output=True, text=True)
    assert rerun.returncode == 0, rerun.stderr
    return out, first, before, rerun.stderr


@pytest.mark.slow
def test_killed_study_resumes_only_what_is_missing(local_study, body_file):
    out, first, before, stderr = local_study
    runs = read_index(out)["runs"]
    assert [r["status"] for r in runs] == ["completed"] * 4
    done = sum(1 for line in stderr.splitlines() if " runs" in line and line.startswith("["))
    kept = int(stderr.split(" run(s) already done")[0].split()[-1])
    assert kept >= 1 and done == 4 - kept
    after = os.stat(out / first["results"])
    assert (after.st_ino, after.st_mtime_ns) == (before.st_ino, before.st_mtime_ns)
    assert not list((out / "runs").glob("*.partial"))
    assert not list((out / "runs").glob("*.progress"))  # the workers' progress files
    # and once more: nothing to do
    again = subprocess.run(study_command(out, body_file), capture_output=True, text=True)
    assert again.returncode == 0 and "running 0" in again.stderr


def _datasets(path):
    """Every dataset (values) and attribute of an HDF5 file, by name."""
    items = {}
    with h5py.File(path, "r") as f:
        def visit(name, node):
            items.update({f"{name}@{k}": v for k, v in node.attrs.items()})
            if isinstance(node, h5py.Dataset):
                items[name] = node[()]
        # the writer's identity (host, process id, start time: how a reader tells a dead
        # writer) names the process that wrote the file, not its results
        items.update({f"@{k}": v for k, v in f.attrs.items() if k != "writer"})
        f.visititems(visit)
    return items


@pytest.mark.slow
def test_dask_cluster_gives_bit_identical_results(local_study, body_file, tmp_path):
    """The same runs on a LocalCluster (2 worker processes, loopback): every dataset and
    attribute of every results file equal, bit for bit (HDF5's object timestamps aside),
    and so the summaries."""
    from distributed import LocalCluster

    from solver.results import read_results
    from solver.results.summary import summarize

    out = tmp_path / "dask"
    planned, _ = plan_study(FIRST, MODELS.split(","), body_file, SHORT)
    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1",
                      dashboard_address=None) as cluster:
        index = run_study(planned, out, scheduler=cluster.scheduler_address)
    assert [r["status"] for r in index["runs"]] == ["completed"] * 4
    local = local_study[0]
    for run in planned:
        mine, theirs = _datasets(out / run.results), _datasets(local / run.results)
        assert mine.keys() == theirs.keys()
        for name, value in mine.items():
            assert np.array_equal(value, theirs[name], equal_nan=value.dtype.kind == "f"
                                  if isinstance(value, np.ndarray) else False), name
        assert summarize(read_results(out / run.results)) == \
            summarize(read_results(local / run.results))


# ---- the report of a study and the paper's findings --------------------------------------

@pytest.fixture(scope="module")
def report(local_study, body_file):
    """The local study extended by a second speed of each family (only the new runs run),
    and its report."""
    out = local_study[0]
    rerun = subprocess.run(study_command(out, body_file, FIRST + MORE, jobs=2),
                           capture_output=True, text=True)
    assert rerun.returncode == 0, rerun.stderr
    assert "4 run(s) already done; running 4" in rerun.stderr
    result = CliRunner().invoke(main, ["report", str(out)])
    assert result.exit_code == 0, result.output
    return out, json.loads((out / "report" / "report.json").read_text())


@pytest.mark.slow
def test_report_files(report):
    out, record = report
    names = {p.name for p in (out / "report").iterdir()}
    assert {"fig11-vertical-force.png", "fig12-lateral-force.png",
            "fig13-longitudinal-force.png", "fig14-contact.png", "fig15-creepages.png",
            "fig16-short-wave-force.png", "fig17-short-wave-spectra.png", "campbell.png",
            "report.md", "report.json", "case-case1-1.csv", "case-case2-4.csv"} <= names
    assert [row["frequency_hz"] for row in record["table4"]] == \
        [pytest.approx(200 / 1.44, rel=1e-6), pytest.approx(350 / 1.44, rel=1e-6)]
    assert [f["id"] for f in record["findings"]] == [f[0] for f in FINDINGS]
    assert "| F1 |" in (out / "report" / "report.md").read_text()
    # the short-wave spectra: the passing frequency v / (3.6 l) of each case, every model,
    # a power per at-rest mode band (0.3 s runs end before the wave: no peak is checked)
    speeds = [row["speed_kmh"] for row in record["short_wave_spectra"]]
    assert speeds == [200.0, 350.0]
    for row in record["short_wave_spectra"]:
        assert row["excitation_hz"] == [pytest.approx(row["speed_kmh"] / 1.44, rel=1e-6)]
        assert set(row["models"]) == set(MODELS.split(","))
        for spectrum in row["models"].values():
            power = spectrum["power_near_at_rest_n2"]
            assert len(power) == len(row["at_rest_distinct_hz"]) > 0
            assert all(p >= 0 for p in power)
    assert "## Short wave: peaks" in (out / "report" / "report.md").read_text()


def _signal(path, key, t0, t1, wheel="1L"):
    """The quantity ``key`` of a results file at ``wheel`` on [t0, t1], read with h5py: a
    total force, the deepest active penetration, the active contact area, a creepage at
    the patch with the largest normal force; NaN where no patch is active."""
    with h5py.File(path, "r") as f:
        time_s = f["time"][:]
        keep = (time_s >= t0 - 1e-9) & (time_s <= t1 + 1e-9)
        w = f[f"wheels/{wheel}"]
        if key.endswith("force_n"):
            return w[f"total/{key}"][:][keep]
        active = w["active"][:][keep] != 0
        contact = active.any(axis=1)
        if key == "penetration_m":
            values = np.where(active, w["penetration_m"][:][keep], 0.0).max(axis=1)
        elif key == "contact_area_m2":
            values = np.where(active, w["contact_area_m2"][:][keep], 0.0).sum(axis=1)
        else:
            main = np.argmax(w["normal_force_n"][:][keep], axis=1)
            values = w[key][:][keep][np.arange(main.size), main]
        return np.where(contact, values, np.nan)


def _statistic(values, name):
    values = values[np.isfinite(values)]
    return {"peak_to_peak": np.ptp(values), "max": values.max(),
            "rms": np.sqrt(np.mean(values ** 2))}[name]


def _ratio(record, case, key, statistic):
    t0, t1 = record["windows_s"][case["case"]]
    rigid, flexible = (_statistic(_signal(case["runs"][m][0], key, t0, t1), statistic)
                       for m in ("rigid", "flexible"))
    return flexible / rigid


@pytest.mark.slow
@pytest.mark.parametrize("identifier", [f[0] for f in FINDINGS])
def test_finding_recomputed_from_the_run_files(report, identifier):
    """Every number of the finding, recomputed from the results files (one realisation:
    the value is the ratio itself; report.json rounds to 7 digits, tolerance 1e-6), and
    the verdict the one the rule gives for those checks."""
    _, record = report
    finding = next(f for f in record["findings"] if f["id"] == identifier)
    family = next(f[2] for f in FINDINGS if f[0] == identifier)
    cases = {c["speed_kmh"]: c for c in record["cases"] if c["family"] == family}
    assert finding["checks"] and finding["verdict"] == verdict(finding["checks"])
    for check in finding["checks"]:
        key, statistic = check["quantity"], check["statistic"]
        if isinstance(check["speed_kmh"], list):  # the change of the difference 1 - ratio
            slow, fast = (_ratio(record, cases[v], key, statistic) for v in check["speed_kmh"])
            expected = (1 - fast) - (1 - slow)
            side = check["bound"]
            assert check["holds"] == (expected > 0 if side == "> 0" else expected < 0)
        else:
            expected = _ratio(record, cases[check["speed_kmh"]], key, statistic)
            assert check["holds"] == (expected < 1)
        assert check["value"]["mean"] == pytest.approx(expected, rel=1e-6, abs=1e-9)
        assert check["value"]["n"] == 1 and check["value"]["low"] is None


def test_findings_with_seeds_hold_only_beyond_the_scatter():
    """Hand-made ratios over three realisations: at 200 km/h 0.80, 0.82, 0.84 (interval
    well below 1: holds), at 400 km/h 0.70, 0.90, 1.10 (mean 0.9 < 1 but the interval
    crosses 1: points, does not hold) -> F1 "partly". The change of 1 - ratio from 200 to
    400 km/h per seed is +0.10, -0.08, -0.26: mean -0.08, so F4 "not reproduced"."""
    from types import SimpleNamespace

    from solver.study.findings import evaluate_findings

    ratios = {(200.0, 0): 0.80, (200.0, 1): 0.82, (200.0, 2): 0.84,
              (400.0, 0): 0.70, (400.0, 1): 0.90, (400.0, 2): 1.10}
    cases = [SimpleNamespace(family="measured", speed_kmh=v, seed=k) for v, k in ratios]
    findings = {f["id"]: f for f in evaluate_findings(
        cases, lambda case, key, statistic: ratios[(case.speed_kmh, case.seed)])}
    low, high = [c for c in findings["F1"]["checks"] if c["quantity"] == "vertical_force_n"]
    assert low["holds"] and not high["holds"] and high["points"]
    assert high["value"]["mean"] == pytest.approx(0.9) and high["value"]["high"] > 1
    assert findings["F1"]["verdict"] == "partly"
    (change, *_) = findings["F4"]["checks"]
    assert change["value"]["mean"] == pytest.approx(-0.08)
    assert findings["F4"]["verdict"] == "not reproduced"
    assert findings["F5"]["verdict"] == "not measured"  # no short-wave case


@pytest.mark.parametrize("where", ["local", pytest.param("dask", marks=pytest.mark.slow)])
def test_a_failed_run_is_recorded_and_the_others_go_on(tmp_path, where):
    """Two runs whose case files are broken after planning: each is recorded as failed
    with the message naming its file, on local processes and on a LocalCluster, and the
    study returns instead of stopping at the first."""
    import shutil

    for name in ("base.toml", "_short_wave.toml", "_measured.toml", "case1-1.toml",
                 "case2-1.toml"):
        shutil.copy(PAPER / name, tmp_path / name)
    cases = [tmp_path / "case1-1.toml", tmp_path / "case2-1.toml"]
    planned, _ = plan_study(cases, ["rigid"], overrides=SHORT)
    for case in cases:
        case.write_text("[case\n")
    out = tmp_path / "study"
    if where == "local":
        index = run_study(planned, out, jobs=2)
    else:
        from distributed import LocalCluster

        with LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                          host="127.0.0.1", dashboard_address=None) as cluster:
            index = run_study(planned, out, scheduler=cluster.scheduler_address)
    assert [r["status"] for r in index["runs"]] == ["failed: InputError"] * 2
    for run, case in zip(index["runs"], cases):
        assert str(case) in run["message"] and "not valid TOML" in run["message"]
    assert read_index(out) == json.loads((out / "study.json").read_text())
