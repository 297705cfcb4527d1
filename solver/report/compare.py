"""The comparison of several runs (`solve report`): per wheel and quantity the time histories
on the window common to all runs, their statistics and their ratios to the first run, and
the Welch spectra of the vertical force with the harmonic excitation frequencies.

The paper's use (section 4, Figs. 11-17) is rigid against flexible wheelsets on the same
case; a speed sweep or a time-step study compares the same way.
"""

from __future__ import annotations

import dataclasses
import json
import math
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from flexwheelset.errors import InputError
from solver.report.metrics import (common_window, harmonic_excitations, is_uniform,
                                   peak_to_peak, ratios_to_reference, rms_difference,
                                   sample_rate, standard_deviation, uniform_resample)
from solver.results.reader import ResultSet
from solver.results.summary import (deepest_penetration, dominant_frequencies, main_patch,
                                    signal_statistics, total_contact_area, welch_spectrum)

#: Spectral peaks listed per run (paper Fig. 17 discusses the two highest).
N_SPECTRUM_PEAKS = 5


def _total(field_name: str) -> Callable:
    return lambda results, wheel: results.totals[wheel][field_name]


def in_contact(patches: dict) -> np.ndarray:
    """Per sample True when the wheel has an active contact patch (False: lifted off)."""
    return np.any(patches["active"] != 0.0, axis=1)


def _per_wheel(per_patches: Callable) -> Callable:
    """A quantity of the wheel's patches, NaN (a gap, not a zero) where it has lifted off."""
    def extract(results, wheel):
        patches = results.patches[wheel]
        return np.where(in_contact(patches), per_patches(patches), np.nan)
    return extract


def _main_patch(field_name: str) -> Callable:
    return _per_wheel(lambda patches: main_patch(patches, field_name))


@dataclass(frozen=True)
class Quantity:
    """A compared time history of a wheel: its key in report.json/csv, label, SI unit, the
    unit and scale of the figures, and how it is taken from a ResultSet."""

    key: str
    label: str
    unit: str
    plot_unit: str
    plot_scale: float
    extract: Callable = field(repr=False, compare=False)


#: What is compared, in the order of the paper's figures: forces (Figs. 11-13), contact
#: geometry (Fig. 14), creepages at the patch carrying the largest normal force (Fig. 15).
QUANTITIES = (
    Quantity("vertical_force_n", "vertical force Q", "N", "kN", 1e-3, _total("vertical_force_n")),
    Quantity("lateral_force_n", "lateral force Y", "N", "kN", 1e-3, _total("lateral_force_n")),
    Quantity("longitudinal_force_n", "longitudinal force X", "N", "kN", 1e-3,
             _total("longitudinal_force_n")),
    Quantity("penetration_m", "penetration", "m", "mm", 1e3, _per_wheel(deepest_penetration)),
    Quantity("contact_area_m2", "contact area", "m^2", "mm$^2$", 1e6, _per_wheel(total_contact_area)),
    Quantity("creepage_longitudinal", "longitudinal creepage", "1", "-", 1.0,
             _main_patch("creepage_longitudinal")),
    Quantity("creepage_lateral", "lateral creepage", "1", "-", 1.0,
             _main_patch("creepage_lateral")),
)
VERTICAL_FORCE = QUANTITIES[0]


@dataclass(frozen=True)
class Statistics:
    """Statistics of a time history on the report window (its SI unit; dominant_hz in Hz)."""

    max: float
    min: float
    mean: float
    rms: float
    std: float
    peak_to_peak: float
    dominant_hz: list

    @classmethod
    def of(cls, signal: np.ndarray, rate_hz: float) -> "Statistics":
        """Those of ``signal`` sampled at ``rate_hz`` (solve summary's, plus spread and std)
        over its samples in contact (the gaps, NaN, where the wheel has lifted off, left
        out; no dominant frequencies across gaps)."""
        finite = signal[np.isfinite(signal)]
        base = signal_statistics(finite, rate_hz)
        return cls(max=base["max"], min=base["min"], mean=base["mean"], rms=base["rms"],
                   std=standard_deviation(finite), peak_to_peak=peak_to_peak(finite),
                   dominant_hz=base["dominant_hz"] if finite.size == signal.size else [])

    def numbers(self) -> dict:
        """The scalar statistics by name."""
        return {k: v for k, v in dataclasses.asdict(self).items() if k != "dominant_hz"}


@dataclass
class RunWindow:
    """One run on the report window: its label, results, the window's samples and facts."""

    label: str
    results: ResultSet
    time: np.ndarray          # s, the samples inside the window
    samples: np.ndarray       # indices of those samples in the results
    rate_hz: float
    uniform: bool
    speed_kmh: float
    wheelset_model: str
    excitations: list         # [HarmonicExcitation] of the run's case

    def signal(self, quantity: Quantity, wheel: str) -> np.ndarray:
        """The time history of ``quantity`` at ``wheel`` on the window (SI)."""
        return np.asarray(quantity.extract(self.results, wheel), dtype=float)[self.samples]


@dataclass
class QuantityRun:
    """A quantity of one run: the signal on the window, its statistics, their ratios to
    the first run's and the RMS of the difference to the first run's signal."""

    label: str
    time: np.ndarray
    values: np.ndarray
    statistics: Statistics
    ratios_to_first: dict
    rms_difference_to_first: float
    resampled_for_difference: bool


@dataclass
class SpectrumRun:
    """Welch spectrum of the vertical force of one run (mean removed) and its peaks."""

    label: str
    frequency_hz: np.ndarray
    psd: np.ndarray           # N^2/Hz
    bin_hz: float
    peaks_hz: list
    peaks_psd: list
    excitation_hz: list
    resampled: bool


@dataclass
class WheelComparison:
    """Everything compared at one wheel."""

    wheel: str
    quantities: list          # (Quantity, [QuantityRun per run])
    spectra: list             # [SpectrumRun per run]


@dataclass
class Comparison:
    """The whole report: the runs, the window, per wheel the comparison, notes for the
    reader (resampling, differing lengths, runs that did not complete)."""

    runs: list
    window: tuple
    wheels: list
    notes: list


def parse_window(text: str | None) -> tuple:
    """(T0, T1) in s from 'T0:T1' ('T0:' and ':T1' leave an end open); (None, None) for None."""
    if text is None:
        return None, None
    parts = text.split(":")
    try:
        if len(parts) != 2:
            raise ValueError
        t0, t1 = (float(p) if p.strip() else None for p in parts)
    except ValueError:
        raise InputError(f"--window {text!r}: expected T0:T1 in seconds, e.g. 0.5:2.0 "
                         "(either end may be left out)") from None
    if t0 is not None and t1 is not None and not t1 > t0:
        raise InputError(f"--window {text!r}: the end {t1:g} s must be after the start {t0:g} s")
    return t0, t1


def default_labels(paths) -> list[str]:
    """Labels of runs from their file names: the stems, or the names when stems repeat,
    numbered when those repeat too."""
    for candidates in ([Path(p).stem for p in paths], [Path(p).name for p in paths]):
        if len(set(candidates)) == len(candidates):
            return candidates
    return [f"{i + 1}:{Path(p).name}" for i, p in enumerate(paths)]


def _window_text(window) -> str:
    return ":".join("" if end is None else f"{end:g}" for end in window)


def _run_on_window(results: ResultSet, label: str, t0: float, t1: float, notes: list):
    """``results`` restricted to [t0, t1] (s) as a RunWindow; notes about it are appended."""
    tol = 1e-9 * float(np.median(np.diff(results.time)))
    samples = np.nonzero((results.time >= t0 - tol) & (results.time <= t1 + tol))[0]
    if samples.size < 2:
        raise InputError(f"{results.path}: {samples.size} output sample(s) in the window "
                         f"{t0:g} .. {t1:g} s; widen --window")
    time = results.time[samples]
    resolved = results.case.get("resolved", {})
    speed = float(resolved.get("case", {}).get("speed_kmh",
                                               results.setup.get("speed_kmh", math.nan)))
    excitations = harmonic_excitations(resolved) if "case" in resolved else []
    if excitations and resolved["case"].get("profile_times_s"):
        notes.append(f"{label}: the speed varies (speed profile); the excitation "
                     f"frequencies are those at the initial {speed:g} km/h")
    if not results.status.startswith("completed"):
        notes.append(f"{label}: the run ended '{results.status}' at "
                     f"{results.time[-1]:g} s ({results.message})")
    uniform = is_uniform(time)
    if not uniform:
        notes.append(f"{label}: output steps are not uniform; its spectrum is taken after "
                     f"linear resampling at {sample_rate(time):g} Hz")
    return RunWindow(label=label, results=results, time=time, samples=samples,
                     rate_hz=sample_rate(time), uniform=uniform, speed_kmh=speed,
                     wheelset_model=resolved.get("wheelset", {}).get("model", "?"),
                     excitations=excitations)


def _lifted_off(run: RunWindow, wheel: str) -> str | None:
    """A note when the wheel has lifted off in some samples of ``run``'s window."""
    lifted = int(np.count_nonzero(~in_contact(run.results.patches[wheel])[run.samples]))
    if not lifted:
        return None
    return (f"{run.label}: wheel {wheel} lifted off in {lifted} of {run.samples.size} samples; "
            "its contact geometry and creepages have gaps there (statistics without them)")


def differences(runs) -> list[str]:
    """Warnings when the compared runs differ in more than what a comparison means to vary
    (the wheelset model, the numerics): in speed, case file or track."""
    def resolved(run):
        return run.results.case.get("resolved", {})

    aspects = {
        "speed": lambda run: f"{run.speed_kmh:g} km/h",
        "case": lambda run: Path(str(run.results.case.get("case_file", "?"))).name,
        "track": lambda run: json.dumps(resolved(run).get("track"), sort_keys=True),
    }
    notes = []
    for aspect, value in aspects.items():
        values = [value(run) for run in runs]
        if len(set(values)) > 1:
            if aspect == "track":  # a whole table: name the distinct ones by number
                values = [f"track {values.index(v) + 1}" for v in values]
            shown = ", ".join(f"{run.label} {v}" for run, v in zip(runs, values))
            notes.append(f"warning: the runs differ in {aspect} ({shown}): the comparison "
                         "mixes that with the wheelset model")
    return notes


def _window_runs(results_list, labels, window) -> tuple[list, tuple, list]:
    """The runs on the window common to all of them and to ``window`` (s, ends may be None):
    ([RunWindow], (t0, t1), notes)."""
    for results in results_list:
        if results.time.size < 2:
            raise InputError(f"{results.path}: {results.time.size} output sample(s); a "
                             "report needs at least two")
    spans = [(float(r.time[0]), float(r.time[-1])) for r in results_list]
    t0, t1 = common_window(spans, window)
    covered = ", ".join(f"{label} {a:g} .. {b:g} s" for label, (a, b) in zip(labels, spans))
    if not t1 > t0:
        asked = "" if window == (None, None) else f" and the window {_window_text(window)} s"
        raise InputError(f"the runs share no time window{asked}: they cover {covered}")
    notes = []
    if len(set(spans)) > 1:
        notes.append(f"runs of different lengths ({covered}): compared on the common window "
                     f"{t0:g} .. {t1:g} s")
    runs = [_run_on_window(r, label, t0, t1, notes) for r, label in zip(results_list, labels)]
    notes += differences(runs)
    rates = [r.rate_hz for r in runs]
    if max(rates) > min(rates) * (1 + 1e-6):
        listed = ", ".join(f"{r.label} {r.rate_hz:g} Hz" for r in runs)
        notes.append(f"output rates differ ({listed}): statistics and spectra use each run's "
                     f"own samples; for the RMS difference to {runs[0].label} the finer run "
                     "is interpolated linearly onto the coarser run's samples")
    return runs, (t0, t1), notes


def _vertical_spectrum(run: RunWindow, wheel: str) -> SpectrumRun:
    """Welch spectrum and peaks of the vertical force of ``run`` at ``wheel`` (paper Fig. 17)."""
    time, signal = run.time, run.signal(VERTICAL_FORCE, wheel)
    if not run.uniform:
        time, signal = uniform_resample(time, signal)
    rate = sample_rate(time)
    frequency, psd = welch_spectrum(signal, rate)
    peaks = dominant_frequencies(signal, rate, N_SPECTRUM_PEAKS)
    index = np.searchsorted(frequency, peaks)  # the peaks are bins of ``frequency``
    bin_hz = float(frequency[1] - frequency[0]) if frequency.size > 1 else math.nan
    return SpectrumRun(label=run.label, frequency_hz=frequency, psd=psd, bin_hz=bin_hz,
                       peaks_hz=peaks, peaks_psd=[float(psd[i]) for i in index],
                       excitation_hz=[e.frequency_hz for e in run.excitations
                                      if e.direction == "vertical"],
                       resampled=not run.uniform)


def _compare_quantity(runs, quantity: Quantity, wheel: str) -> list[QuantityRun]:
    """``quantity`` at ``wheel`` in every run, the first run being the reference."""
    signals = [run.signal(quantity, wheel) for run in runs]
    statistics = [Statistics.of(values, run.rate_hz) for run, values in zip(runs, signals)]
    reference = statistics[0].numbers()
    compared = []
    for run, values, stats in zip(runs, signals, statistics):
        difference, resampled = rms_difference(run.time, values, runs[0].time, signals[0])
        compared.append(QuantityRun(
            label=run.label, time=run.time, values=values, statistics=stats,
            ratios_to_first=ratios_to_reference(stats.numbers(), reference),
            rms_difference_to_first=difference, resampled_for_difference=resampled))
    return compared


def compare_runs(results_list, labels=None, wheels=None, window=(None, None)) -> Comparison:
    """Compare runs (ResultSets, the first is the reference of the ratios).

    labels: one per run (default: the file stems); wheels: names like "1L" (default: the
    first run's first wheel); window: (T0, T1) s, either end None. InputError for labels
    that do not match the runs, a wheel missing from a run, or an empty window.
    """
    if not results_list:
        raise InputError("no results files given")
    labels = list(labels) if labels else default_labels([r.path for r in results_list])
    if len(labels) != len(results_list):
        raise InputError(f"--labels: {len(labels)} label(s) ({', '.join(labels)}) for "
                         f"{len(results_list)} results file(s); give one per file")
    if len(set(labels)) != len(labels):
        raise InputError(f"--labels: {', '.join(labels)}: labels must differ")
    wheels = list(wheels) if wheels else [results_list[0].wheel_names[0]]
    for results in results_list:
        for wheel in wheels:
            if wheel not in results.wheel_names:
                raise InputError(f"--wheel {wheel}: {results.path} has no wheel {wheel!r}; it "
                                 f"has {', '.join(results.wheel_names)}")
    runs, span, notes = _window_runs(results_list, labels, window)
    notes += [note for wheel in wheels for run in runs
              if (note := _lifted_off(run, wheel)) is not None]
    compared = [WheelComparison(wheel=wheel,
                                quantities=[(q, _compare_quantity(runs, q, wheel))
                                            for q in QUANTITIES],
                                spectra=[_vertical_spectrum(run, wheel) for run in runs])
                for wheel in wheels]
    return Comparison(runs=runs, window=span, wheels=compared, notes=notes)


def run_body_file(run: RunWindow) -> str | None:
    """The flexible-body file a run was made with, if it is still there (None otherwise)."""
    body = run.results.case.get("resolved", {}).get("wheelset", {}).get("body")
    return body if body and Path(body).is_file() else None


def whirl_marks(run: RunWindow) -> list[tuple[str, float]]:
    """The whirl frequencies (label, Hz) of a flexible run's wheelset at its speed, seen
    from the ground (solver.flexible.campbell, the body file's Campbell data); empty for a
    rigid run or when its body file is gone."""
    body = run_body_file(run)
    if run.wheelset_model == "rigid" or body is None or not math.isfinite(run.speed_kmh):
        return []
    from solver.flexible.campbell import body_campbell

    return body_campbell(body, [run.speed_kmh]).marks(0)
