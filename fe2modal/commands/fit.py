"""`fe2modal fit`: FE model updating of the parametric wheelset's assumed dimensions."""

from __future__ import annotations

import os
from pathlib import Path

import click

from flexwheelset.errors import InputError
from fe2modal.fit import (OBJECTIVES, TARGET_SETS, apply_values, assumed_bounds, check_targets, fit_wheelset,
                          fit_log_path, parse_bound_items, parse_target_items, read_start, read_targets,
                          report_text, resolve_parameters, write_report)
from fe2modal.mesh import BRAKE_DISC_ARRANGEMENTS, BrakeDiscs, WheelsetDimensions, write_inp

# The dimensions varied unless --vary says otherwise: those that set the wheels' and the axle's
# bending and umbrella stiffness and mass (web, rim, axle body and bore, disc-to-web band).
DEFAULT_VARY = ("web_thickness_rim", "web_thickness_hub", "rim_inner_diameter", "axle_body_diameter",
                "axle_bore_diameter", "wheel_disc_band_width")


@click.command("fit")
@click.option("-o", "--output", type=click.Path(path_type=Path, dir_okay=False), required=True,
              help="Fitted wheelset deck (.inp, fine mesh); the report goes beside it "
                   "(OUTPUT.fit.json, OUTPUT.fit-dimensions.csv, OUTPUT.fit-modes.csv).")
@click.option("--targets", "target_spec", default=None,
              help=f"Target frequencies: {' or '.join(TARGET_SETS)} (Sun et al. 2024 Table 1) or a file "
                   "(CSV family,frequency_hz or JSON).")
@click.option("--target", "target_items", multiple=True, metavar="FAMILY=HZ",
              help="A target mode by type, e.g. '2nd bending=184.85' (repeatable; after --targets).")
@click.option("--vary", multiple=True, metavar="NAME",
              help=f"Assumed dimension to fit (repeatable) [default: {', '.join(DEFAULT_VARY)}].")
@click.option("--start", "start_file", type=click.Path(path_type=Path, dir_okay=False, exists=True), default=None,
              help="Start from the dimensions of an earlier fit (its OUTPUT.fit.json) or of a JSON object "
                   "{dimension: metres}; the others keep their defaults.")
@click.option("--bound", "bound_items", multiple=True, metavar="NAME=LO,HI",
              help="Narrower bounds (m) for a varied dimension, inside its physical ones.")
@click.option("--brake-discs", type=click.Choice(BRAKE_DISC_ARRANGEMENTS), default=BrakeDiscs.arrangement,
              show_default=True, help="Brake-disc arrangement of the wheelset.")
@click.option("--profile", default="S1002", show_default=True, help="Wheel profile revolved as the tread.")
@click.option("--coarse-size", type=float, default=0.15, show_default=True,
              help="Axle element size of the fitting mesh, m (0.15 with --coarse-rim-size 0.05: within 1.7 % of "
                   "the default mesh, a fifth of its time).")
@click.option("--coarse-rim-size", type=float, default=0.05, show_default=True,
              help="Wheel element size of the fitting mesh, m.")
@click.option("--size", type=float, default=0.06, show_default=True, help="Axle element size of the checked mesh, m.")
@click.option("--rim-size", type=float, default=None, help="Wheel element size of the checked mesh, m [default: 0.6 x --size].")
@click.option("--solver", type=click.Choice(["embedded", "calculix"]), default="embedded", show_default=True,
              help="Eigen-solver of the fine check (the coarse iterations use the embedded one).")
@click.option("--count", type=click.IntRange(7), default=20, show_default=True,
              help="Modes solved per model, the six rigid ones included.")
@click.option("--step", type=click.FloatRange(0.01, 0.5), default=0.1, show_default=True,
              help="Finite-difference step, fraction of each dimension's bound range.")
@click.option("--max-iterations", type=click.IntRange(0), default=8, show_default=True,
              help="Gauss-Newton iterations per coarse fit.")
@click.option("--tolerance", type=click.FloatRange(0, 1), default=0.005, show_default=True,
              help="Coarse fit stops when every |f / target - 1| is below this.")
@click.option("--fine-passes", type=click.IntRange(1), default=2, show_default=True,
              help="Fine checks at most; after a miss the coarse fit is repeated against targets "
                   "corrected by the fine/coarse frequency ratios.")
@click.option("--fine-tolerance", type=click.FloatRange(0, 1), default=0.02, show_default=True,
              help="A fine check within this of every target ends the fit.")
@click.option("--jobs", type=click.IntRange(1), default=os.cpu_count() or 1, show_default="the core count",
              help="Worker processes solving models side by side (the finite-difference sensitivities, "
                   "a fine check with its coarse twin); a coarse model needs about 2.5 GiB, the fine one (default "
                   "--size) about 5 GiB.")
@click.option("--objective", type=click.Choice(OBJECTIVES), default="least-squares", show_default=True,
              help="Minimise the sum of squared residuals, or the largest one (minimax: every mode within "
                   "the narrowest band the dimensions allow).")
def command(output, target_spec, target_items, vary, start_file, bound_items, brake_discs, profile, coarse_size,
            coarse_rim_size, size, rim_size, solver, count, step, max_iterations, tolerance, fine_passes,
            fine_tolerance, jobs, objective):
    """CALIBRATE the parametric wheelset to target modal frequencies (FE model updating).

    Adjusts the assumed dimensions of `fe2modal mesh` (each within physical bounds stated in
    fe2modal/mesh.py) by sensitivity-based least squares on a coarse mesh, pairing modes by
    type (bending, umbrella, torsion ...), then checks the result on the fine mesh. The
    wheelset written is CALIBRATED to the targets: its frequencies are fitted, not predicted.
    """
    targets = read_targets(target_spec) if target_spec else []
    targets = check_targets(targets + parse_target_items(target_items), "--targets/--target")
    if not output.suffix.lower() == ".inp":
        raise InputError(f"-o {output}: the fitted mesh is written as an ABAQUS/CalculiX deck (.inp)")
    dimensions, discs = WheelsetDimensions(), BrakeDiscs(brake_discs)
    if start_file is not None:
        dimensions, discs = apply_values(dimensions, discs, read_start(start_file, WheelsetDimensions, BrakeDiscs))
    start = {**dimensions.__dict__, **discs.__dict__}
    parameters = resolve_parameters([n.replace("-", "_") for n in vary] or DEFAULT_VARY, start,
                                    assumed_bounds(WheelsetDimensions, BrakeDiscs), parse_bound_items(bound_items))
    dimensions.check()
    discs.check(dimensions)
    output.parent.mkdir(parents=True, exist_ok=True)
    log_path = fit_log_path(output)
    # every model solution goes to the log as it comes, so that a fit that stops (an error, a
    # kill, Ctrl-C) leaves its record and says where it stopped
    with log_path.open("w") as log:
        def progress(message):
            click.echo(message)
            log.write(message + "\n")
            log.flush()

        try:
            fit, wheelset = fit_wheelset(targets, parameters, dimensions, discs, profile,
                                         (coarse_size, coarse_rim_size), (size, rim_size), count, solver, step,
                                         max_iterations, tolerance, fine_passes, fine_tolerance, jobs, objective,
                                         progress=progress)
        except BaseException as exc:
            log.write(f"stopped before the end: {type(exc).__name__}: {exc}\n")
            click.echo(f"fit stopped before the end; the model solutions so far are in {log_path}", err=True)
            raise
    write_inp(output, wheelset, title="fe2modal parametric wheelset (m), dimensions CALIBRATED by fe2modal fit to "
                                      + ", ".join(f"{f} {hz:g} Hz" for f, hz in targets) + " (not predicted)")
    paths = write_report(output, fit)
    click.echo(report_text(fit))
    click.echo(f"wrote {output}, {', '.join(str(p) for p in paths.values())}, {log_path}")
