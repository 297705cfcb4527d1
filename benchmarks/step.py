"""The step a case needs: the car of benchmarks/vehicle.py (or any case file, ``--case``)
run at a sequence of halved steps, each compared with the finest.

The criteria on halving the step: the force RMS and the force maxima within 1 %. The
RMS is taken about the mean (the dynamic part; with the static wheel load in it the RMS
would pass at any step) and the lateral maximum as the largest |Y|. Per step the worst wheel
of each quantity is printed, with the steps accepted without Newton convergence and the
lift-offs of the run. The output rate stays the case's (the car's 1000 Hz), so that every
run is sampled at the same instants: the steps should divide the output interval.

With ``--model flexible`` the wheelsets are the flexible ones of ``--body`` (default: the
reference wheelset of meshes/, reduced by `fe2modal convert`), with the body's rolling radius,
as `benchmarks/vehicle.py --model flexible` runs them.

    python benchmarks/step.py [--case FILE] [--model flexible [--body FILE]] [--duration 1.0]
                              [--dt 5e-4,2.5e-4,1.25e-4,6.25e-5] [--json]
"""

import argparse
import json
import tempfile
import time
from pathlib import Path

from solver import runtime  # noqa: E402

runtime.configure()  # the compiled-kernel cache and reference counts, before numba loads

import numpy as np

from solver.case import load_case
from solver.dynamics.case import RunCase
from solver.dynamics.run import execute, prepare_run
from solver.results.reader import read_results
from _cases import CASE, add_case_arguments, build_reference_body, checked_case, same_body

#: (results total, name in the output, statistic)
MEASURES = (("vertical_force_n", "vertical_rms", lambda s: np.std(s)),
            ("vertical_force_n", "vertical_max", np.max),
            ("lateral_force_n", "lateral_rms", lambda s: np.std(s)),
            ("lateral_force_n", "lateral_max", lambda s: np.max(np.abs(s))))


def run(case, overrides, duration_s, dt_s, path):
    """Run the case file with step dt_s into ``path``; returns (results, CPU s, events)."""
    loaded = load_case(case, RunCase, [f"case.duration_s={duration_s}",
                                       f"integrator.dt_s={dt_s}", *overrides])
    prepared = prepare_run(loaded.value)
    start = time.process_time()
    outcome = execute(prepared, path)
    return read_results(path), time.process_time() - start, outcome.events


def statistics(results):
    """{measure: {wheel: value}} of a run."""
    return {name: {w: float(stat(results.totals[w][field])) for w in results.wheel_names}
            for field, name, stat in MEASURES}


def compare(steps, duration_s, case=CASE, overrides=()):
    """Per step: the worst relative change of each measure against the finest step."""
    runs = {}
    with tempfile.TemporaryDirectory() as folder:
        for dt in steps:
            results, cpu, events = run(case, overrides, duration_s, dt,
                                       Path(folder) / f"{dt:g}.h5")
            runs[dt] = (statistics(results), cpu, events)
    finest = runs[min(steps)][0]
    table = []
    for dt in steps:
        stats, cpu, events = runs[dt]
        row = {"dt_s": dt, "cpu_s": cpu,
               "unconverged_steps": sum(e[1].startswith("step accepted") for e in events),
               "lift_offs": sum(e[1] == "lift-off" for e in events)}
        for name, values in stats.items():
            change = {w: values[w] / finest[name][w] - 1.0 for w in values}
            wheel = max(change, key=lambda w: abs(change[w]))
            row[name] = {"wheel": wheel, "relative_change": change[wheel]}
        table.append(row)
    return table


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_case_arguments(parser, "case file (default: the preset car, "
                               "cases/examples/crh380a_spectrum.toml)",
                       "wheelset model (rigid: the case's own)")
    parser.add_argument("--duration", type=float, default=1.0, help="simulated time, s")
    parser.add_argument("--dt", default="5e-4,2.5e-4,1.25e-4,6.25e-5",
                        help="steps to compare, s, comma-separated (the finest is the reference)")
    parser.add_argument("--json", action="store_true", help="print JSON")
    args = parser.parse_args()
    steps = sorted((float(x) for x in args.dt.split(",")), reverse=True)
    case = checked_case(parser, args.case)
    with tempfile.TemporaryDirectory() as folder:
        overrides = []
        if args.model == "flexible":
            overrides = [*same_body(args.body or build_reference_body(folder)),
                         "wheelset.model=flexible"]
        table = compare(steps, args.duration, case, overrides)
    if args.json:
        print(json.dumps(table, indent=2))
        return
    print(f"{case.name}, {args.model} wheelsets: change against dt = {min(steps):g} s "
          f"(worst wheel), {args.duration:g} s simulated")
    for row in table:
        cells = "  ".join(f"{name} {100 * row[name]['relative_change']:+6.2f} % "
                          f"({row[name]['wheel']})" for _, name, _ in MEASURES)
        print(f"dt {row['dt_s']:<8g} {cells}  unconverged {row['unconverged_steps']}, "
              f"lift-offs {row['lift_offs']}, CPU {row['cpu_s']:.1f} s")


if __name__ == "__main__":
    main()
