"""The report of a study directory (`solve report OUT`): the paper's figures (Figs. 11-17),
a table per case, Table 4 and the paper's findings checked (solver.study.findings), in
``OUT/report/``: PNG figures, ``case-<case>.csv``, ``report.json`` and ``report.md``.

Each case (and track realisation) is compared with solver.report.compare_runs, the rigid
run first, on the second half of the run by default (the first half settles the car and
runs onto the irregularities); the models are told apart by the runs' resolved
``wheelset.model``, the excitation families by the case's irregularities (random or
measured: the paper's Case 1; harmonic: its Case 2), never by a file name.
"""

from __future__ import annotations

import dataclasses
import json
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from flexwheelset.errors import InputError
from solver.report.compare import QUANTITIES, compare_runs, run_body_file, whirl_marks
from solver.report.metrics import excitation_frequency_hz, harmonic_excitations
from solver.report.output import STATISTICS, rounded, write_text
from solver.study.findings import Spread, evaluate_findings
from solver.study.index import is_finished, read_index
from solver.study.plan import DEFAULT_MODELS

#: The paper's Table 4 (Hz at km/h) for the 0.4 m short wave, quoted to compare with.
PAPER_TABLE4_HZ = {200.0: 138.89, 250.0: 173.61, 280.0: 194.44, 350.0: 243.05}
#: Time shown by the force figures (s): the end of the window (paper Figs. 11-15 show about
#: 1 s, Fig. 16 0.08 s).
FIGURE_SPAN_S = 1.0
SHORT_WAVE_SPAN_S = 0.08
#: The speeds of the paper's Figs. 12-13 (Y and X at Cases 1-2, 1-5, 1-6) and Figs. 14-15
#: (Case 1-3).
FIG12_SPEEDS_KMH = (250.0, 350.0, 400.0)
FIG14_SPEED_KMH = 300.0
#: Statistics shown in the per-case tables.
TABLE_STATISTICS = ("max", "min", "rms", "peak_to_peak")


@dataclass
class CaseRuns:
    """One case and track realisation of the study: its runs compared, rigid first."""

    case: str
    seed: int | None
    family: str          # "measured" (random or measured track), "short-wave" (harmonic)
    speed_kmh: float
    files: dict          # model -> results file
    comparison: object   # solver.report.Comparison, labels = models

    def statistic(self, model: str, key: str, statistic: str):
        wheel = self.comparison.wheels[0]
        for quantity, runs in wheel.quantities:
            if quantity.key == key:
                for run in runs:
                    if run.label == model:
                        return run.statistics.numbers()[statistic]
        return None


def family(resolved: dict) -> str:
    """The excitation family of a resolved case from its irregularities."""
    kinds = {entry.get("type") for entry in resolved.get("track", {}).get("irregularities", [])}
    if "harmonic" in kinds:
        return "short-wave"
    return "measured" if kinds & {"spectrum", "measured"} else "none"


def _model_order(models) -> list:
    known = [m for m in DEFAULT_MODELS if m in models]
    return known + sorted(set(models) - set(known))


def default_window(results_list) -> tuple:
    """The second half of the shortest run: (T/2, None)."""
    return (min(float(r.time[-1]) for r in results_list) / 2.0, None)


def load_cases(directory, wheel="1L", window=None) -> tuple[list, list]:
    """([CaseRuns], notes) of the finished runs of the study in ``directory``."""
    from solver.results import read_results

    index = read_index(directory)
    notes, groups = [], {}
    for entry in index["runs"]:
        if not is_finished(entry["status"]):
            notes.append(f"{entry['name']}: {entry['status']} {entry['message']}".strip()
                         + "; left out")
            continue
        groups.setdefault((entry["case"], entry["seed"]), {})[entry["model"]] = \
            Path(directory) / entry["results"]
    cases = []
    for (case, seed), files in groups.items():
        models = _model_order(files)
        results = [read_results(files[m]) for m in models]
        resolved = results[0].case["resolved"]
        comparison = compare_runs(results, labels=models, wheels=[wheel],
                                  window=window or default_window(results))
        notes += [f"{case}{'' if seed is None else f' seed {seed}'}: {n}"
                  for n in comparison.notes]
        cases.append(CaseRuns(case=case, seed=seed, family=family(resolved),
                              speed_kmh=float(resolved["case"]["speed_kmh"]),
                              files={m: str(files[m]) for m in models},
                              comparison=comparison))
    if not cases:
        raise InputError(f"{directory}: no finished runs to report on")
    cases.sort(key=lambda c: (c.family, c.speed_kmh, c.case, c.seed or 0))
    return cases, notes


def flexible_to_rigid(case: CaseRuns, key: str, statistic: str, model="flexible"):
    """``statistic`` of ``model`` over that of the rigid run, None when one is missing or the
    rigid one is zero (or, for a mean, either is near zero)."""
    from solver.report.metrics import mean_near_zero, ratio

    if statistic == "mean" and any(
            mean_near_zero({"mean": case.statistic(m, key, "mean"),
                            "rms": case.statistic(m, key, "rms")}) for m in (model, "rigid")):
        return None
    return ratio(case.statistic(model, key, statistic), case.statistic("rigid", key, statistic))


def _by_case(cases) -> dict:
    grouped = {}
    for case in cases:
        grouped.setdefault(case.case, []).append(case)
    return grouped


def case_tables(cases) -> list[dict]:
    """Per case: per quantity and model the statistics (mean over the realisations) and
    the ratios flexible/rigid, flexible-nonrotating/rigid and flexible/flexible-nonrotating
    (the rotation effect) with their spread."""
    tables = []
    for name, members in _by_case(cases).items():
        models = list(members[0].files)
        pairs = [(m, "rigid") for m in models if m != "rigid" and "rigid" in models]
        if {"flexible", "flexible-nonrotating"} <= set(models):
            pairs.append(("flexible", "flexible-nonrotating"))
        quantities = []
        for quantity in QUANTITIES:
            rows = {m: {s: _mean([c.statistic(m, quantity.key, s) for c in members])
                        for s in STATISTICS} for m in models}
            ratios = []
            for of, to in pairs:
                spreads = {s: Spread.of(_ratio(c, quantity.key, s, of, to) for c in members)
                           for s in TABLE_STATISTICS}
                ratios.append({"of": of, "to": to,
                               **{s: spread.as_dict() for s, spread in spreads.items()}})
            quantities.append({"key": quantity.key, "label": quantity.label,
                               "unit": quantity.unit, "models": rows, "ratios": ratios})
        first = members[0]
        tables.append({"case": name, "family": first.family, "speed_kmh": first.speed_kmh,
                       "seeds": [c.seed for c in members],
                       "runs": {m: [c.files[m] for c in members if m in c.files]
                                for m in models},
                       "quantities": quantities})
    return tables


def _mean(values):
    values = [v for v in values if v is not None and math.isfinite(v)]
    return float(np.mean(values)) if values else None


def _ratio(case, key, statistic, of, to):
    from solver.report.metrics import ratio

    return ratio(case.statistic(of, key, statistic), case.statistic(to, key, statistic))


def table4(cases) -> list[dict]:
    """Paper Table 4: the passing frequency f = v / (3.6 l) of each short-wave case."""
    rows = {}
    for case in cases:
        resolved = case.comparison.runs[0].results.case["resolved"]
        for excitation in harmonic_excitations(resolved):
            rows[(case.speed_kmh, excitation.wavelength_m)] = {
                "case": case.case, "speed_kmh": case.speed_kmh,
                "wavelength_m": excitation.wavelength_m,
                "frequency_hz": excitation_frequency_hz(case.speed_kmh,
                                                        excitation.wavelength_m),
                "paper_hz": PAPER_TABLE4_HZ.get(case.speed_kmh)
                if math.isclose(excitation.wavelength_m, 0.4) else None}
    return [rows[k] for k in sorted(rows)]


def _csv(table: dict) -> str:
    import csv
    import io

    buffer = io.StringIO()
    writer = csv.writer(buffer, lineterminator="\n")
    ratio_names = [f"{r['of']}/{r['to']}" for r in table["quantities"][0]["ratios"]]
    writer.writerow(["quantity", "unit", "model", *TABLE_STATISTICS,
                     *(f"{name} {s}" for name in ratio_names for s in TABLE_STATISTICS)])
    for quantity in table["quantities"]:
        for model, values in quantity["models"].items():
            ratio_cells = []
            for entry in quantity["ratios"]:
                ratio_cells += ["" if model != entry["of"] else
                                Spread(**entry[s]).text() for s in TABLE_STATISTICS]
            writer.writerow([quantity["key"], quantity["unit"], model,
                             *("" if values[s] is None else f"{values[s]:.6g}"
                               for s in TABLE_STATISTICS), *ratio_cells])
    return buffer.getvalue()


# ---------------------------------------------------------------------------- figures

def _quantity_runs(case: CaseRuns, key: str):
    wheel = case.comparison.wheels[0]
    return next((q, runs) for q, runs in wheel.quantities if q.key == key)


def _first_realisations(cases, family_name):
    seen, chosen = set(), []
    for case in cases:
        if case.family == family_name and case.case not in seen:
            seen.add(case.case)
            chosen.append(case)
    return chosen


def _span(case: CaseRuns, length: float):
    t1 = case.comparison.window[1]
    return (max(case.comparison.window[0], t1 - length), t1)


def _panels_figure(panels, keys, title):
    """A grid: a row per case in ``panels``, a column per quantity key, models overlaid."""
    import matplotlib.pyplot as plt

    from solver.report.figures import overlay_axis

    figure, axes = plt.subplots(len(panels), len(keys), squeeze=False,
                                figsize=(6.5 * len(keys), 2.4 * len(panels) + 0.8))
    for row, case in enumerate(panels):
        for column, key in enumerate(keys):
            quantity, runs = _quantity_runs(case, key)
            axis = axes[row, column]
            overlay_axis(axis, quantity, runs, _span(case, FIGURE_SPAN_S))
            axis.set_title(f"{case.case}, {case.speed_kmh:g} km/h", fontsize=9)
    for axis in axes[-1]:
        axis.set_xlabel("time (s)")
    figure.suptitle(title)
    figure.tight_layout()
    return figure


def _short_wave_time_figure(cases):
    """Paper Fig. 16: Q of every short-wave speed overlaid, a panel per model."""
    import matplotlib.pyplot as plt

    from solver.report.figures import overlay_axis

    models = _model_order({m for c in cases for m in c.files})
    figure, axes = plt.subplots(1, len(models), squeeze=False, figsize=(6.5 * len(models), 4.2))
    for axis, model in zip(axes[0], models):
        for case in cases:
            quantity, runs = _quantity_runs(case, "vertical_force_n")
            chosen = [dataclasses.replace(r, label=f"{case.speed_kmh:g} km/h")
                      for r in runs if r.label == model]
            span = _span(case, SHORT_WAVE_SPAN_S)
            # the paper's Fig. 16 overlays the speeds on their own times; here each on the
            # last SHORT_WAVE_SPAN_S of its window, shifted to the first case's times
            shift = _span(cases[0], SHORT_WAVE_SPAN_S)[0] - span[0]
            chosen = [dataclasses.replace(r, time=r.time + shift) for r in chosen]
            overlay_axis(axis, quantity, chosen, (span[0] + shift, span[1] + shift))
        axis.set_title(f"{model} wheelset", fontsize=10)
        axis.set_xlabel("time (s)")
    figure.suptitle("Fig. 16: vertical force under the short wave")
    figure.tight_layout()
    return figure


def _spectra_figure(cases, marks_by_speed):
    """Paper Fig. 17: Welch spectra of Q per short-wave speed, models overlaid, the
    excitation and the whirl frequencies at that speed marked."""
    import matplotlib.pyplot as plt

    from solver.report.figures import spectrum_axis

    figure, axes = plt.subplots(len(cases), 1, squeeze=False, figsize=(9, 3.6 * len(cases)))
    for axis, case in zip(axes[:, 0], cases):
        spectrum_axis(axis, case.comparison.wheels[0].spectra,
                      marks_by_speed.get(case.speed_kmh, ()))
        axis.set_title(f"{case.case}, {case.speed_kmh:g} km/h", fontsize=9)
    figure.suptitle("Fig. 17: spectra of the vertical force (whirl frequencies of the "
                    "flexible wheelset dotted)")
    figure.tight_layout()
    return figure


def whirl_by_speed(cases) -> dict:
    """speed (km/h) -> whirl marks [(label, Hz)] of the flexible run of each case (one
    Campbell solution per speed: the report's table and Fig. 17 share them)."""
    return {case.speed_kmh: whirl_marks(run) for case in cases
            for run in case.comparison.runs if run.wheelset_model == "flexible"}


def _campbell_diagram(cases):
    """The flexible runs' body file's Campbell diagram over 0..400 km/h (None without a
    flexible run whose body file is still there)."""
    from solver.flexible.campbell import body_campbell

    bodies = [run_body_file(run) for case in cases for run in case.comparison.runs
              if run.wheelset_model == "flexible"]
    bodies = [body for body in bodies if body is not None]
    return body_campbell(bodies[0], np.arange(0.0, 401.0, 25.0)) if bodies else None


def short_wave_spectra(cases, whirl: dict) -> list[dict]:
    """Per short-wave case (its first realisation): the excitation frequency, the flexible
    wheelset's at-rest mode and whirl frequencies at its speed (``whirl``: whirl_by_speed),
    and per model the peaks of
    the vertical force's Welch spectrum (paper Fig. 17), so that which model shows a peak
    at the at-rest bending frequency is read from numbers (docs/wheelset-models.md)."""
    rows = []
    for case in _first_realisations(cases, "short-wave"):
        spectra = case.comparison.wheels[0].spectra
        flexible = [r for r in case.comparison.runs if r.wheelset_model != "rigid"]
        body = run_body_file(flexible[0]) if flexible else None
        at_rest = []
        if body is not None:
            from flexwheelset.body import read_body

            at_rest = [float(f) for f in read_body(body).frequencies_hz]
        modes = _distinct(at_rest)
        rows.append({
            "case": case.case, "speed_kmh": case.speed_kmh,
            "excitation_hz": spectra[0].excitation_hz if spectra else [],
            "at_rest_hz": at_rest, "whirl_hz": dict(whirl.get(case.speed_kmh, [])),
            "band_half_width_hz": MODE_BAND_HZ,
            "models": {s.label: {"bin_hz": s.bin_hz, "peaks_hz": s.peaks_hz,
                                 "peaks_psd_n2_per_hz": s.peaks_psd,
                                 "power_near_at_rest_n2": [_band_power(s, f) for f in modes]}
                       for s in spectra},
            "at_rest_distinct_hz": modes})
    return rows


#: Half width (Hz) of the band about an at-rest mode frequency whose spectral power the
#: report gives: wider than the whirl split of the bending pairs at 200 km/h (about 15 Hz
#: for the 1st bending of the reference wheelset), so read the power of the nonrotating
#: model near f0 against the rotating model's, whose whirls leave the band at speed.
MODE_BAND_HZ = 10.0


def _distinct(frequencies, within=0.5) -> list:
    """The frequencies with the members of each bending pair (within ``within`` Hz) once."""
    kept = []
    for f in sorted(frequencies):
        if not kept or f - kept[-1] > within:
            kept.append(f)
    return kept


def _band_power(spectrum, centre) -> float:
    """Power (N^2) of a SpectrumRun within MODE_BAND_HZ of ``centre``: the PSD integrated
    by the trapezoidal rule over the bins in the band."""
    inside = np.abs(spectrum.frequency_hz - centre) <= MODE_BAND_HZ
    return float(np.trapz(spectrum.psd[inside], spectrum.frequency_hz[inside])) \
        if np.count_nonzero(inside) > 1 else math.nan


def write_figures(cases, directory: Path, whirl: dict) -> list[Path]:
    """The paper's figures for the cases the study has, Fig. 17 marked with ``whirl``
    (whirl_by_speed); the paths written."""
    import matplotlib

    matplotlib.use("Agg")
    from solver.figures import save_figure
    from solver.report.figures import campbell_figure

    measured = _first_realisations(cases, "measured")
    short = _first_realisations(cases, "short-wave")
    written = []

    def save(figure, name):
        save_figure(figure, directory / name)
        written.append(directory / name)

    if measured:
        save(_panels_figure(measured, ("vertical_force_n",), "Fig. 11: vertical force Q"),
             "fig11-vertical-force.png")
        chosen = [c for c in measured if c.speed_kmh in FIG12_SPEEDS_KMH] or measured
        save(_panels_figure(chosen, ("lateral_force_n",), "Fig. 12: lateral force Y"),
             "fig12-lateral-force.png")
        save(_panels_figure(chosen, ("longitudinal_force_n",), "Fig. 13: longitudinal force X"),
             "fig13-longitudinal-force.png")
        near = [min(measured, key=lambda c: abs(c.speed_kmh - FIG14_SPEED_KMH))]
        save(_panels_figure(near, ("penetration_m", "contact_area_m2"),
                            "Fig. 14: penetration and contact area"), "fig14-contact.png")
        save(_panels_figure(near, ("creepage_longitudinal", "creepage_lateral"),
                            "Fig. 15: creepages"), "fig15-creepages.png")
    if short:
        save(_short_wave_time_figure(short), "fig16-short-wave-force.png")
        save(_spectra_figure(short, whirl), "fig17-short-wave-spectra.png")
        diagram = _campbell_diagram(short)
        if diagram is not None:
            wavelengths = sorted({row["wavelength_m"] for row in table4(short)})
            save(campbell_figure(diagram.speeds_kmh, diagram.spin_hz, diagram.lines,
                                 wavelengths), "campbell.png")
    return written


# ---------------------------------------------------------------------------- report

def _markdown(record: dict) -> str:
    lines = [f"# Study report: {record['study']}", "",
             f"Wheel {record['wheel']}; statistics on {record['window']}. Ratios are "
             "flexible / rigid (and flexible / flexible-nonrotating: the rotation effect); "
             "with several track realisations a ratio is the mean with the 95 % prediction "
             "interval over them.", "", "## Findings of the paper", "",
             "| id | paper | verdict | measured |", "|---|---|---|---|"]
    for finding in record["findings"]:
        lines.append(f"| {finding['id']} | {finding['paper']} | **{finding['verdict']}** | "
                     f"{finding['measured']} |")
    lines += ["", "Verdict rule: reproduced when every check holds beyond the scatter over "
              "the realisations, partly when at least one check points the paper's way, "
              "not reproduced when none does (solver/study/findings.py).", ""]
    if record["table4"]:
        lines += ["## Table 4: short-wave passing frequency f = v / (3.6 l)", "",
                  "| case | v (km/h) | l (m) | f (Hz) | paper (Hz) |", "|---|---|---|---|---|"]
        lines += [f"| {r['case']} | {r['speed_kmh']:g} | {r['wavelength_m']:g} | "
                  f"{r['frequency_hz']:.2f} | {'' if r['paper_hz'] is None else r['paper_hz']} |"
                  for r in record["table4"]]
        lines.append("")
    if record["short_wave_spectra"]:
        lines += ["## Short wave: peaks of the vertical force spectrum (Fig. 17)", "",
                  "Peaks by height, Hz; at rest, the flexible body's modes: "
                  + ", ".join(f"{f:.1f}" for f in record["short_wave_spectra"][0]["at_rest_hz"])
                  + " Hz.", "",
                  "| case | v (km/h) | excitation (Hz) | model | peaks (Hz) |",
                  "|---|---|---|---|---|"]
        for row in record["short_wave_spectra"]:
            for model, spectrum in row["models"].items():
                lines.append(f"| {row['case']} | {row['speed_kmh']:g} | "
                             + ", ".join(f"{f:.2f}" for f in row["excitation_hz"]) + f" | {model} | "
                             + ", ".join(f"{f:.1f}" for f in spectrum["peaks_hz"]) + " |")
        first = record["short_wave_spectra"][0]
        lines += ["", f"Power of the vertical force within {first['band_half_width_hz']:g} Hz "
                  "of each at-rest mode frequency, N^2:", "",
                  "| case | model | " + " | ".join(f"{f:.1f} Hz" for f in
                                                   first["at_rest_distinct_hz"]) + " |",
                  "|---|---|" + "---|" * len(first["at_rest_distinct_hz"])]
        for row in record["short_wave_spectra"]:
            for model, spectrum in row["models"].items():
                lines.append(f"| {row['case']} | {model} | " + " | ".join(
                    f"{v:.3g}" for v in spectrum["power_near_at_rest_n2"]) + " |")
        lines.append("")
    lines += ["## Cases", ""]
    for table in record["cases"]:
        lines += [f"### {table['case']} ({table['family']}, {table['speed_kmh']:g} km/h"
                  + (f", seeds {', '.join(str(s) for s in table['seeds'])}"
                     if table["seeds"] != [None] else "") + ")", "",
                  "| quantity | model | max | min | rms | peak-to-peak | ratio of max | "
                  "ratio of peak-to-peak |", "|---|---|---|---|---|---|---|---|"]
        for quantity in table["quantities"]:
            for model, values in quantity["models"].items():
                ratio = next((r for r in quantity["ratios"] if r["of"] == model), None)
                cells = [("" if values[s] is None else f"{values[s]:.4g}")
                         for s in TABLE_STATISTICS]
                ratio_cells = ["", ""] if ratio is None else [
                    f"{Spread(**ratio['max']).text()} (to {ratio['to']})",
                    Spread(**ratio["peak_to_peak"]).text()]
                lines.append(f"| {quantity['key']} ({quantity['unit']}) | {model} | "
                             + " | ".join(cells + ratio_cells) + " |")
        lines.append("")
    lines += ["## Figures", ""] + [f"![{Path(f).stem}]({Path(f).name})"
                                   for f in record["figures"]]
    if record["notes"]:
        lines += ["", "## Notes", ""] + [f"- {note}" for note in record["notes"]]
    return "\n".join(lines) + "\n"


def study_report(directory, output=None, wheel="1L", window=None) -> dict:
    """Write the report of the study in ``directory`` to ``output`` (default
    ``directory/report``); the report.json record."""
    directory = Path(directory)
    output = Path(output) if output is not None else directory / "report"
    if output.exists() and not output.is_dir():
        raise InputError(f"-o {output}: exists and is not a directory")
    cases, notes = load_cases(directory, wheel, window)
    output.mkdir(parents=True, exist_ok=True)
    whirl = whirl_by_speed(_first_realisations(cases, "short-wave"))
    figures = write_figures(cases, output, whirl)
    tables = case_tables(cases)
    for table in tables:
        write_text(output / f"case-{table['case']}.csv", _csv(table))
    findings = evaluate_findings(cases, flexible_to_rigid)
    record = rounded({
        "study": str(directory), "wheel": wheel,
        "window": ("the second half of each run" if window is None else
                   f"{window[0]} .. {window[1]} s"),
        "windows_s": {f"{c.case}" + ("" if c.seed is None else f"-seed{c.seed}"):
                      list(c.comparison.window) for c in cases},
        "findings": findings, "table4": table4(cases),
        "short_wave_spectra": short_wave_spectra(cases, whirl), "cases": tables,
        "figures": [str(f) for f in figures], "notes": notes})
    write_text(output / "report.json", json.dumps(record, indent=1) + "\n")
    write_text(output / "report.md", _markdown(record))
    return record
