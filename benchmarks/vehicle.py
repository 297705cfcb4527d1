"""Speed of `solve run`: the preset car at 350 km/h on the Chinese spectrum, or any case file.

Prints the real-time factor of `solve run` (seconds per simulated second, CPU time of this
process: the machine is shared) at the case's own step and output rate (the preset car's
1.25e-4 s is the step it needs, see below; ``--case`` runs another case file as shipped, for
example cases/paper/case1-3.toml at its 1.25e-4 s and 2000 Hz; ``--dt`` overrides the step):
the whole run loop of solver.dynamics.run.execute, with the contact recorded at each output
sample and the results written to a temporary HDF5 file, after a 0.01 s run that loads the
compiled code; what a run costs once (creating and closing the results file) is taken out by
subtracting a 0.1 s run of the same case. Each run is repeated 3 times; each stretch of steps
between output collections (one call of the integrator) counts with its least CPU time over
the repeats, and the rest of the run (the output written, the file) with its least, so that
a burst of load on the machine spoils one stretch of one repeat, not the figure. Halving the
step from there (benchmarks/step.py, 1 s) changes no wheel's vertical or lateral force
maximum or dynamic RMS (about the mean) by 1 % (at most 0.43 %); from 5e-4 and 2.5e-4 it does
(up to 4.3 % and 1.8 %; docs/benchmarks.md has the paper's cases too). The error is second
order in the step and lies in the 150-250 Hz band: the wheelsets bounce on the Hertz springs
of the rigid rails at 191 Hz, 10 steps a period at 5e-4 s, and generalized-alpha's period
error and damping grow as (omega dt)^2. No wheel lifts off and every step converges at each
of these steps. Then where the time goes: contact (kernel evaluations of all wheelsets at
each Newton iteration), Jacobian (finite-difference rebuilds, eqs. 26-27, their contact calls
included), linear solve (LU factorisations and back substitutions) and the rest (suspension,
inertia, bookkeeping, the output). The split multiplies the counts of the run by unit costs
timed in compiled loops at the final state, so it is an estimate; "other_s" is what the run
took beyond them.

With ``--model flexible`` the case runs twice back to back in this process, rigid and then
with the flexible wheelset of ``--body`` (default: the reference wheelset of meshes/, reduced
by `fe2modal convert` into a temporary folder), both with the body's nominal rolling radius
(vehicle.wheel_radius_m), mass and inertia (wheelset.body) so that they differ only in the
wheelset model; the flexible result
gets "ratio_to_rigid", its real-time factor over the rigid one's.

    python benchmarks/vehicle.py [--case FILE] [--duration 1.0] [--dt DT]
                                 [--model flexible [--body FILE]] [--json] [--compare REV]
                                 [--rounds N]

The result carries the targets of docs/benchmarks-speed.md ("targets") and the case run
("case"). ``--compare REV`` runs this benchmark of git revision REV with the same options in
this run (benchmarks/_previous.py) and adds "previous" (its result) and "ratio_to_previous"
(this real-time factor over its). ``--rounds N`` runs each version N times, alternating, and
keeps each one's least real-time factor ("real_time_factor_range" has all of them): on a
machine whose speed drifts one run of each can differ by more than a change gains.
"""

import argparse
import json
import tempfile
import time
from pathlib import Path

from solver import runtime  # noqa: E402

runtime.configure()  # the compiled-kernel cache and reference counts, before numba loads

import numpy as np
from numba import njit

from _cases import (CASE, ROOT, add_case_arguments, build_reference_body, checked_case,
                    same_body)
from _previous import previous_figures
from solver._numba_runtime import plain_reference_counts
from solver.case import load_case
from solver.dynamics.case import RunCase
from solver.dynamics.integrators.common import (PART_ALL, force_jacobian, lu_factor,
                                                lu_solve)
from solver.dynamics.run import execute, prepare_run
from solver.dynamics.system import evaluate_system

#: The short run whose cost is subtracted (s).
START_S = 0.1
#: Each run is timed this many times, the least CPU time of each stretch of steps counts (the
#: machine is shared, and the garbage collector and the file system add up to 0.1 s at random).
REPEATS = 3
#: Real-time factors aimed at (one core of the 2-core benchmark machine, docs/benchmarks-speed.md).
TARGETS = {"rigid_real_time_factor": 0.25, "flexible_real_time_factor": 0.35,
           "flexible_over_rigid": 1.3}


@njit(cache=True)
def repeat_contact(data, t, q, v, force, mass, n):
    """n evaluations of the contact of every wheelset (part = wheelset index)."""
    for _ in range(n):
        for w in range(data.ws_body.shape[0]):
            evaluate_system(data, t, q, v, w, force, mass)


@njit(cache=True)
def repeat_all(data, t, q, v, force, mass, n):
    """n evaluations of every force and the mass matrix."""
    for _ in range(n):
        evaluate_system(data, t, q, v, PART_ALL, force, mass)


@njit(cache=True)
def repeat_jacobian(data, t, q, v, alpha, fd_step, block_start, block_size, jac, f0, f1,
                    mass, qw, vw, n):
    """n finite-difference Jacobians."""
    for _ in range(n):
        force_jacobian(data, t, q, v, alpha, fd_step, block_start, block_size, jac, f0, f1,
                       mass, qw, vw)


@njit(cache=True)
def repeat_factor(matrix, work, pivots, extents, n):
    """n LU factorisations of a copy of ``matrix`` (the copy included)."""
    for _ in range(n):
        work[:, :] = matrix
        lu_factor(work, pivots, extents)


@njit(cache=True)
def repeat_solve(lu, pivots, extents, b, n):
    """n back substitutions with the factors ``lu``."""
    for _ in range(n):
        lu_solve(lu, pivots, extents, b)


def _cpu(fn, *args):
    start = time.process_time()
    fn(*args)
    return time.process_time() - start


def timed_execute(prepared, path):
    """Run ``prepared`` into ``path``; returns (CPU s of each call of the integrator's advance,
    in order, CPU s of the rest of the run)."""
    advance = prepared.integrator.advance
    stretches = []

    def timed_advance(n_steps):
        start = time.process_time()
        outcome = advance(n_steps)
        stretches.append(time.process_time() - start)
        return outcome

    prepared.integrator.advance = timed_advance
    total = _cpu(execute, prepared, path)
    return np.array(stretches), total - sum(stretches)


def measure(case, duration_s, dt_s=None, overrides=()):
    """Run the case file ``case`` at its own step (or ``dt_s``); returns the JSON-safe result
    dict."""
    step = [] if dt_s is None else [f"integrator.dt_s={dt_s}"]

    def prepared_case(duration):
        loaded = load_case(case, RunCase, [f"case.duration_s={duration}", *step, *overrides])
        return prepare_run(loaded.value)

    def best_of_repeats(duration):
        """(CPU time of a run of ``duration``, each stretch of steps and the rest at their
        least over REPEATS runs; the last run's PreparedRun)."""
        stretches, rests = [], []
        for _ in range(REPEATS):
            prepared = prepared_case(duration)
            each, rest = timed_execute(prepared, Path(folder) / "run.h5")
            stretches.append(each)
            rests.append(rest)
        # the runs are deterministic, so their stretches are the same steps in every repeat
        assert len({len(each) for each in stretches}) == 1, "the repeats took other stretches"
        return float(np.min(stretches, axis=0).sum()) + min(rests), prepared

    with tempfile.TemporaryDirectory() as folder:
        # a short run first compiles (or loads from the cache) everything outside the timing
        execute(prepared_case(0.01), Path(folder) / "warm-up.h5")
        # the cost per simulated second: a run of duration_s less one of START_S, so that
        # what a run costs once (creating the results file, closing it) drops out
        start_cpu, start = best_of_repeats(START_S)
        full_cpu, prepared = best_of_repeats(duration_s)
        wall = full_cpu - start_cpu
    integ = prepared.integrator
    steps = integ.stats.steps - start.integrator.stats.steps
    iterations = integ.stats.newton_iterations - start.integrator.stats.newton_iterations
    updates = integ.stats.jacobian_updates - start.integrator.stats.jacobian_updates
    p, data = integ.problem, integ.problem.data
    n = p.n
    force, f1, qw, vw = (np.zeros(n) for _ in range(4))
    mass, jac, work = (np.zeros((n, n)) for _ in range(3))
    reps = 200
    repeat_contact(data, integ.t, integ.q, integ.v, force, mass, 1)
    contact = _cpu(repeat_contact, data, integ.t, integ.q, integ.v, force, mass, reps) / reps
    repeat_all(data, integ.t, integ.q, integ.v, force, mass, 1)
    everything = _cpu(repeat_all, data, integ.t, integ.q, integ.v, force, mass, reps) / reps
    alpha = integ.coefficients[3] / (integ.coefficients[2] * integ.dt)
    args = (data, integ.t, integ.q, integ.v, alpha, p.fd_step, p.block_start, p.block_size,
            jac, force, f1, mass, qw, vw)
    repeat_jacobian(*args, 1)
    jacobian = _cpu(repeat_jacobian, *args, 20) / 20
    evaluate_system(data, integ.t, integ.q, integ.v, PART_ALL, force, mass)
    matrix = mass - 1e-8 * jac
    pivots, extents = np.zeros(n, dtype=np.int64), np.zeros((2, n), dtype=np.int64)
    repeat_factor(matrix, work, pivots, extents, 1)
    factor = _cpu(repeat_factor, matrix, work, pivots, extents, reps) / reps
    repeat_solve(work, pivots, extents, force.copy(), 1)
    solve = _cpu(repeat_solve, work, pivots, extents, force.copy(), reps) / reps
    split = {
        "contact_s": iterations * contact,
        "jacobian_s": updates * jacobian,
        # the iteration matrix is factorised once per Jacobian, back-substituted per iteration
        "linear_solve_s": updates * factor + iterations * solve,
        "other_s": 0.0,
    }
    split["other_s"] = max(wall - sum(split.values()), 0.0)
    simulated = steps * integ.dt
    return {"real_time_factor": wall / simulated, "dt_s": integ.dt,
            "output_rate_hz": prepared.case.output.rate_hz, "simulated_s": simulated,
            "wall_s": wall, "steps": steps,
            "newton_iterations_per_step": iterations / steps,
            "jacobian_updates": updates,
            "plain_reference_counts": plain_reference_counts(), "unit_costs_s": {
                "contact_all_wheelsets": contact, "all_forces": everything,
                "jacobian": jacobian, "lu_factor": factor, "lu_solve": solve},
            "split": split}


def measure_flexible(case, duration_s, dt_s, body):
    """Run the case rigid, then with the flexible wheelset of the body file ``body``,
    both with its nominal rolling radius, mass and inertia; returns the flexible result with
    "ratio_to_rigid" (flexible over rigid real-time factor) and "rigid" (the rigid result)."""
    same = same_body(body)
    rigid = measure(case, duration_s, dt_s, same)
    flexible = measure(case, duration_s, dt_s, same + ["wheelset.model=flexible"])
    flexible["ratio_to_rigid"] = flexible["real_time_factor"] / rigid["real_time_factor"]
    flexible["rigid"] = rigid
    return flexible


def least(results):
    """The result of the run with the least real-time factor."""
    return min(results, key=lambda result: result["real_time_factor"])


def spread(results):
    """[least, largest] real-time factor of the runs."""
    factors = [result["real_time_factor"] for result in results]
    return [min(factors), max(factors)]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    add_case_arguments(parser, "case file to run as shipped (default: the preset car, "
                               "cases/examples/crh380a_spectrum.toml)",
                       "wheelset model (flexible: also runs the rigid one to compare)")
    parser.add_argument("--duration", type=float, default=1.0, help="simulated time, s")
    parser.add_argument("--dt", type=float,
                        help="time step, s (default: the case's own; the preset car's 1.25e-4 "
                             "is the step it needs, see above)")
    parser.add_argument("--json", action="store_true", help="print JSON")
    parser.add_argument("--compare", metavar="REV",
                        help="also run git revision REV's benchmark with the same options")
    parser.add_argument("--rounds", type=int, default=1,
                        help="runs of each version (alternating with REV's), the least counts")
    args = parser.parse_args()
    if args.rounds < 1:
        parser.error(f"--rounds must be at least 1, got {args.rounds}")
    case = checked_case(parser, args.case)
    # the preset car's options are those every earlier version takes
    options = ["--duration", str(args.duration), "--model", args.model]
    if args.dt is not None:
        options += ["--dt", str(args.dt)]
    if case != CASE:
        options += ["--case", str(case)]
    if args.body is not None:
        options += ["--body", str(args.body.resolve())]
    with tempfile.TemporaryDirectory() as folder:
        body = args.body
        if args.model == "flexible" and body is None:
            body = build_reference_body(folder)
        runs, previous = [], []
        # this version and REV alternately, so that a change of the machine's speed between
        # rounds favours neither; each keeps its least real-time factor
        for _ in range(args.rounds):
            runs.append(measure(case, args.duration, args.dt) if args.model == "rigid"
                        else measure_flexible(case, args.duration, args.dt, body))
            if args.compare:
                previous.append(previous_figures(args.compare, "vehicle.py", options))
    result = least(runs)
    result["case"] = str(case.relative_to(ROOT)) if case.is_relative_to(ROOT) else str(case)
    result["targets"] = TARGETS
    result["rounds"] = args.rounds
    result["real_time_factor_range"] = spread(runs)
    if args.compare:
        result["previous"] = least(previous)
        result["previous"]["real_time_factor_range"] = spread(previous)
        result["ratio_to_previous"] = (result["real_time_factor"]
                                       / result["previous"]["real_time_factor"])
    if args.json:
        print(json.dumps(result, indent=2))
        return
    print(f"{result['case']}, {args.model} wheelsets, dt = {result['dt_s']:g} s, output "
          f"{result['output_rate_hz']:g} Hz: real-time factor {result['real_time_factor']:.2f} "
          f"({result['newton_iterations_per_step']:.2f} Newton iterations per step, "
          f"{result['jacobian_updates']} Jacobians; numba reference counts "
          f"{'plain' if result['plain_reference_counts'] else 'atomic'})")
    for key, value in result["split"].items():
        print(f"  {key:16} {value:8.3f} s  ({100 * value / result['wall_s']:.0f} %)")
    if "ratio_to_rigid" in result:
        print(f"rigid wheelsets of the same body: real-time factor "
              f"{result['rigid']['real_time_factor']:.2f}; flexible / rigid "
              f"{result['ratio_to_rigid']:.2f}")
    if args.rounds > 1:
        print("least of {} runs; all runs {:.3f}-{:.3f}".format(
            args.rounds, *result["real_time_factor_range"]))
    if "previous" in result:
        print(f"revision {args.compare}: real-time factor "
              f"{result['previous']['real_time_factor']:.2f} (runs "
              "{:.3f}-{:.3f}); ratio ".format(*result["previous"]["real_time_factor_range"])
              + f"{result['ratio_to_previous']:.2f}")


if __name__ == "__main__":
    main()
