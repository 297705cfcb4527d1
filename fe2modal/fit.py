"""FE model updating: assumed dimensions of a model adjusted to target modal frequencies.

Sensitivity-based least squares, the standard method of FE model updating (docs/references.md
[Friswell 1995], ch. 7 "Sensitivity methods"): with parameters x (dimensions, each within its
physical bounds) and target frequencies t_k, minimise sum_k r_k^2 with r_k = f_k(x) / t_k - 1.
The modes are paired by mode type (bending, umbrella, torsion, with their ordinals), never by
index, so a mode that moves past another keeps its target. The sensitivity matrix
S = dr/dx is taken by forward differences (one model solution per parameter), the Gauss-Newton
step is a bounded linear least-squares problem inside a trust region, and S is then kept up
to date by Broyden's rank-one update (docs/references.md [Broyden 1965]) instead of being
recomputed: one model solution per iteration.

A model solution means meshing and an eigen-analysis, so the iterations run on a coarse mesh;
the fitted model is then checked on the fine mesh. The coarse mesh is stiffer, by a factor
c_k = f_fine / f_coarse per mode that depends little on x, so when the fine check misses,
the coarse fit is repeated against t_k / c_k (the discretisation-error correction of two-level
updating) and checked on the fine mesh again.

The result is a CALIBRATED model: its frequencies agree with the targets because they were
made to, and are no prediction of them.
"""

from __future__ import annotations

import csv
import io
import json
import multiprocessing
import os
import re
import tempfile
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field, fields, replace
from pathlib import Path
from typing import Callable

import numpy as np
from scipy.optimize import linprog, lsq_linear

from flexwheelset.errors import InputError

# Table 1 of docs/references.md [Sun 2024]: free-free wheelset modes (family, Hz) in the paper's
# order; each bending family is a degenerate pair (vertical and longitudinal), 8 modes in all.
PAPER_TABLE_1 = (("1st bending", 92.024), ("2nd bending", 184.85), ("1st umbrella", 273.69),
                 ("3rd bending", 324.53), ("2nd umbrella", 474.72))
TARGET_SETS = {"paper-table1": PAPER_TABLE_1}

FAMILY_PATTERN = re.compile(r"^(\d+)(st|nd|rd|th) [a-z0-9-]+$")
MESH_ATTEMPTS, MESH_SHRINK = 3, 0.9  # a failed gmsh mesh is retried with 10 % smaller elements
FAMILY_GAP = 0.01  # relative gap within which consecutive modes of one family are one (pair) entry


# ---------------------------------------------------------------------------------------------
# Mode types
# ---------------------------------------------------------------------------------------------
def families_from_labels(frequencies_hz, labels) -> list[tuple[str, float, int]]:
    """[(family, mean frequency Hz, members)] from ascending frequencies and their mode labels
    ("1st bending vertical" -> "1st bending"), the members of a degenerate pair merged."""
    families: list[tuple[str, float, int]] = []
    for frequency, label in zip(frequencies_hz, labels):
        family = " ".join(label.split()[:2])
        if families and families[-1][0] == family and abs(frequency - families[-1][1]) < FAMILY_GAP * frequency:
            name, mean, members = families[-1]
            families[-1] = (name, (mean * members + frequency) / (members + 1), members + 1)
        else:
            families.append((family, float(frequency), 1))
    return families


def mode_families(mesh, modes) -> list[tuple[str, float, int]]:
    """Families of the elastic modes of a solid of revolution, ascending, pairs merged.

    mesh   meshio.Mesh (body frame: axis y); modes  ModalResults on its points
    Uses the convert step's labeller (fe2modal.reduction: circumferential harmonic, dominant
    component, rim-to-hub axial motion). Returns [(family, mean frequency Hz, members)], family
    like "1st bending", "1st umbrella", "1st axial", "1st torsion", "1st 2-diameter".
    """
    from fe2modal.fe import scalar_mass_matrix
    from fe2modal.reduction import RIGID_FREQUENCY_HZ, lumped_weights, mode_labels, summarise_modes

    weights = lumped_weights(scalar_mass_matrix(mesh, 1.0))  # relative weights: any density
    elastic = modes.frequencies_hz > RIGID_FREQUENCY_HZ
    f = modes.frequencies_hz[elastic]
    summaries = summarise_modes(mesh.points, weights, np.transpose(modes.shapes[elastic], (1, 2, 0)))
    return families_from_labels(f, mode_labels(f, summaries))


def _ordinal(n: int) -> str:
    return {1: "1st", 2: "2nd", 3: "3rd"}.get(n, f"{n}th")


def wheelset_families(families: list[tuple[str, float, int]]) -> list[tuple[str, float, int]]:
    """The wheelset's names as in the paper's Table 1: the umbrella modes (rims against hubs)
    and the in-phase umbrella (labelled "axial": the axle moves against both rims) are the
    1st, 2nd, ... umbrella in ascending order; other families keep their names."""
    out, umbrellas = [], 0
    for family, frequency, members in families:
        if family.split()[1] in ("umbrella", "axial"):
            umbrellas += 1
            family = f"{_ordinal(umbrellas)} umbrella"
        out.append((family, frequency, members))
    return out


def paper_families(families: list[tuple[str, float, int]]) -> list[tuple[str, float, int]]:
    """Bending and umbrella families only (the paper's table lists neither the torsion nor the
    2-diameter wheel modes), umbrella-like 'axial' renamed and renumbered."""
    return [entry for entry in wheelset_families(families) if entry[0].split()[1] in ("bending", "umbrella")]


def order_kept(families: list[tuple[str, float, int]], targets) -> bool:
    """Whether the target families come in the targets' order among the model's ascending families."""
    wanted = [family for family, _ in targets]
    return [family for family, _, _ in families if family in wanted] == wanted


# ---------------------------------------------------------------------------------------------
# Targets and parameters
# ---------------------------------------------------------------------------------------------
def check_targets(targets, source: str) -> list[tuple[str, float]]:
    """[(family, Hz)] validated: family like "2nd bending", frequency positive, families unique."""
    out = []
    for family, frequency in targets:
        family = " ".join(str(family).split()).lower()
        if not FAMILY_PATTERN.match(family):
            raise InputError(f"{source}: target mode {family!r} is not a mode type like '1st bending', "
                             "'2nd umbrella' or '1st torsion'")
        try:
            value = float(frequency)
        except (TypeError, ValueError):
            raise InputError(f"{source}: target {family!r} has frequency {frequency!r}, expected a number in Hz") from None
        if not (np.isfinite(value) and value > 0):
            raise InputError(f"{source}: target {family!r} has frequency {frequency!r}, expected a positive number in Hz")
        if family in (f for f, _ in out):
            raise InputError(f"{source}: target mode {family!r} given twice")
        out.append((family, value))
    if not out:
        raise InputError(f"{source}: no target frequencies")
    return out


def parse_target_items(items) -> list[tuple[str, str]]:
    """--target 'FAMILY=HZ' options as [(family, frequency text)], for check_targets."""
    pairs = []
    for item in items:
        if "=" not in item:
            raise InputError(f"--target {item!r}: expected FAMILY=HZ, e.g. '2nd bending=184.85'")
        family, _, frequency = item.rpartition("=")
        pairs.append((family, frequency))
    return pairs


def read_targets(spec: str) -> list[tuple[str, float]]:
    """Targets from a named set (TARGET_SETS) or a file: CSV with columns family,frequency_hz,
    or JSON, a list of {"family", "frequency_hz"} or an object family -> Hz."""
    if spec in TARGET_SETS:
        return list(TARGET_SETS[spec])
    path = Path(spec)
    if not path.is_file():
        raise InputError(f"--targets {spec}: neither a file nor one of {', '.join(TARGET_SETS)}")
    text = path.read_text()
    if path.suffix.lower() == ".json":
        try:
            data = json.loads(text)
        except json.JSONDecodeError as exc:
            raise InputError(f"{path}: not JSON ({exc})") from None
        if isinstance(data, dict):
            return check_targets(data.items(), str(path))
        if isinstance(data, list) and all(isinstance(row, dict) for row in data):
            try:
                return check_targets([(row["family"], row["frequency_hz"]) for row in data], str(path))
            except KeyError as exc:
                raise InputError(f"{path}: each target needs 'family' and 'frequency_hz', one lacks {exc}") from None
        raise InputError(f"{path}: expected a list of {{family, frequency_hz}} or an object family -> Hz")
    rows = list(csv.DictReader(io.StringIO(text)))
    if not rows or not {"family", "frequency_hz"} <= set(rows[0]):
        raise InputError(f"{path}: expected a CSV with a header line 'family,frequency_hz'")
    return check_targets([(row["family"], row["frequency_hz"]) for row in rows], str(path))


@dataclass(frozen=True)
class Parameter:
    """A dimension being fitted: start value and bounds (m), and why those bounds."""

    name: str
    start: float
    lower: float
    upper: float
    reason: str


def assumed_bounds(*dataclasses_) -> dict[str, tuple[float, float, str]]:
    """name -> (lower, upper, reason) of every field with physical bounds in the given dataclasses
    (the assumed dimensions of fe2modal.mesh.WheelsetDimensions and BrakeDiscs)."""
    return {f.name: f.metadata["bounds"] for cls in dataclasses_ for f in fields(cls) if "bounds" in f.metadata}


def resolve_parameters(names, start: dict[str, float], bounds: dict[str, tuple[float, float, str]],
                       narrower: dict[str, tuple[float, float]] | None = None) -> list[Parameter]:
    """Parameters for the names to vary, with their physical bounds, optionally narrowed.

    start     name -> current value;  bounds  assumed_bounds(...)
    narrower  name -> (lower, upper) inside the physical bounds (--bound)
    InputError for an unknown or non-assumed name, bounds out of order or outside the physical
    ones, or a start value outside the bounds.
    """
    names = list(dict.fromkeys(names))
    if not names:
        raise InputError("--vary: no dimension to fit")
    narrower = dict(narrower or {})
    for name in list(names) + list(narrower):
        if name not in bounds:
            raise InputError(f"{name}: not an assumed dimension with physical bounds; the fittable ones are "
                             f"{', '.join(sorted(bounds))}")
    stray = set(narrower) - set(names)
    if stray:
        raise InputError(f"--bound {', '.join(sorted(stray))}: not among the dimensions to vary (--vary)")
    out = []
    for name in names:
        lower, upper, reason = bounds[name]
        if name in narrower:
            lo, hi = narrower[name]
            if not lo < hi:
                raise InputError(f"--bound {name}={lo:g},{hi:g}: the lower bound must be below the upper one")
            if lo < lower or hi > upper:
                raise InputError(f"--bound {name}={lo:g},{hi:g}: outside the physical bounds {lower:g}..{upper:g} m "
                                 f"({reason})")
            lower, upper = lo, hi
        if not lower <= start[name] <= upper:
            raise InputError(f"{name}: start value {start[name]:g} m lies outside its bounds {lower:g}..{upper:g} m")
        out.append(Parameter(name, float(start[name]), float(lower), float(upper), reason))
    return out


def read_start(path, *dataclasses_) -> dict[str, float]:
    """Start dimensions (name -> m) from a JSON file: an earlier fit's OUTPUT.fit.json (its
    "fitted_m") or a plain {"name": metres} object; every name a field of the dataclasses
    (WheelsetDimensions, BrakeDiscs), every value a number (the geometry checks of the mesher
    judge whether they make a wheelset). InputError naming the file and the entry otherwise."""
    try:
        document = json.loads(Path(path).read_text())
    except (OSError, ValueError) as exc:
        raise InputError(f"--start {path}: cannot read it as JSON ({exc})") from exc
    values = document.get("fitted_m", document) if isinstance(document, dict) else None
    if not isinstance(values, dict) or not values:
        raise InputError(f"--start {path}: expected a fit report (\"fitted_m\") or an object of dimension: metres")
    known = {f.name for dc in dataclasses_ for f in fields(dc) if f.type in ("float", float)}
    for name, value in values.items():
        if name not in known:
            raise InputError(f"--start {path}: {name!r} is not a wheelset dimension")
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not np.isfinite(value):
            raise InputError(f"--start {path}: {name} = {value!r}, expected a number of metres")
    return {name: float(value) for name, value in values.items()}


def parse_bound_items(items) -> dict[str, tuple[float, float]]:
    """--bound 'NAME=LO,HI' options (m) as name -> (lo, hi)."""
    out = {}
    for item in items:
        name, _, values = item.partition("=")
        try:
            lo, hi = (float(v) for v in values.split(","))
        except ValueError:
            raise InputError(f"--bound {item!r}: expected NAME=LO,HI in m, e.g. web_thickness_rim=0.024,0.036") from None
        out[name.strip().replace("-", "_")] = (lo, hi)
    return out


# ---------------------------------------------------------------------------------------------
# Sensitivity-based least squares
# ---------------------------------------------------------------------------------------------
@dataclass
class LeastSquaresFit:
    """Outcome of gauss_newton: x (fitted), residuals r(x), the sensitivity matrix dr/ds in the
    scaled parameters s = (x - lower) / (upper - lower), and one record per model solution."""

    x: np.ndarray
    residuals: np.ndarray
    jacobian: np.ndarray
    history: list[dict] = field(default_factory=list)


def forward_difference_jacobian(evaluate: Callable, s: np.ndarray, r: np.ndarray, step: float) -> np.ndarray:
    """dr/ds by forward differences of size `step` in the scaled parameters (0..1), each step
    towards the interior so that it stays inside the bounds, and the other way where there is
    no model (NaN residuals); evaluate(points, kind) -> residuals of all the trial points at
    once (they may be solved in parallel)."""
    steps = np.where(s + step <= 1.0, step, -step)
    unit = np.eye(len(s))
    columns = [(r_j - r) / h for r_j, h in zip(evaluate([s + h * unit[j] for j, h in enumerate(steps)],
                                                         "sensitivity"), steps)]
    broken = [j for j, column in enumerate(columns) if not np.all(np.isfinite(column))]
    backward = [j for j in broken if 0.0 <= s[j] - steps[j] <= 1.0]
    for j, r_j in zip(backward, evaluate([s - steps[j] * unit[j] for j in backward], "sensitivity")):
        columns[j] = (r_j - r) / -steps[j]
    broken = [j for j, column in enumerate(columns) if not np.all(np.isfinite(column))]
    if broken:
        raise InputError(f"no model on either side of the finite-difference step of parameter(s) {broken} "
                         "(counted from 0): narrow their bounds or take a smaller step")
    return np.column_stack(columns) if columns else np.empty((len(r), 0))


#: What a fit minimises: the sum of the squared residuals (FE model updating's usual choice,
#: [Friswell 1995] ch. 7) or the largest residual (a Chebyshev fit: every mode within the
#: least possible band, for a requirement stated per mode).
OBJECTIVES = ("least-squares", "minimax")


def linearised_step(jac: np.ndarray, r: np.ndarray, lo: np.ndarray, hi: np.ndarray,
                    objective: str = "least-squares") -> np.ndarray:
    """The step ds within lo..hi that minimises the objective of r + jac ds: a bounded linear
    least-squares problem, or for "minimax" the linear programme min t subject to
    -t <= r + jac ds <= t."""
    if objective == "least-squares":
        return lsq_linear(jac, -r, bounds=(lo, hi)).x
    m, n = jac.shape
    ones = np.ones((m, 1))
    result = linprog(np.r_[np.zeros(n), 1.0], A_ub=np.block([[jac, -ones], [-jac, -ones]]), b_ub=np.r_[-r, r],
                     bounds=list(zip(lo, hi)) + [(0.0, None)], method="highs")
    return result.x[:n]


def objective_value(r: np.ndarray, objective: str = "least-squares") -> float:
    """The measure a step must lower: |r| (2-norm) or max |r_k|."""
    return float(np.linalg.norm(r) if objective == "least-squares" else np.abs(r).max())


def gauss_newton(residual: Callable[[np.ndarray], np.ndarray], x0, lower, upper, step: float = 0.1,
                 max_iterations: int = 8, tolerance: float = 0.005, jacobian: np.ndarray | None = None,
                 progress=print, workers: Callable = map, objective: str = "least-squares") -> LeastSquaresFit:
    """Bounded Gauss-Newton with a trust region and Broyden updates of the sensitivities.

    residual        x -> r (relative frequency errors); each call is one model solution;
                    NaN where x has no model (a step there is rejected, the region shrunk)
    x0, lower, upper  start and bounds (arrays, m)
    step            finite-difference step as a fraction of each parameter's bound range
                    (large enough to rise above the remeshing noise of the frequencies)
    max_iterations  Gauss-Newton steps after the sensitivities (after two rejected steps in a
                    row the updated sensitivities are taken again by finite differences)
    tolerance       stop when every |r_k| is below this
    jacobian        dr/ds from an earlier fit to reuse (skips the finite differences)
    workers         map-like callable, workers(residual, xs): how several residuals are
                    evaluated (the finite differences); the built-in map, or an executor's
                    map to solve them in parallel (as scipy.optimize's `workers`)
    objective       one of OBJECTIVES: least squares, or minimax (each step a linear programme)
    """
    x0, lower, upper = (np.asarray(a, dtype=float) for a in (x0, lower, upper))
    span = upper - lower
    history: list[dict] = []

    def evaluate(scaled_points, kind):
        xs = [lower + p * span for p in scaled_points]
        rs = [np.asarray(r, dtype=float) for r in workers(residual, xs)]
        for x, r in zip(xs, rs):
            history.append({"kind": kind, "x": x.tolist(), "residuals": r.tolist()})
            progress(f"  {kind}: x = [{', '.join(f'{v:.6g}' for v in x)}], residuals "
                     f"[{', '.join(f'{v * 100:+.2f}' for v in r)}] %")
        return rs

    s = (x0 - lower) / span
    (r,) = evaluate([s], "start")
    jac = forward_difference_jacobian(evaluate, s, r, step) if jacobian is None else jacobian.copy()
    updated = jacobian is not None  # jac carries Broyden updates (or an earlier fit's sensitivities)
    radius, rejected = 0.3, 0  # trust region in scaled parameters; rejected steps in a row
    for _ in range(max_iterations):
        if np.abs(r).max() <= tolerance:
            break
        if rejected >= 2 and updated:
            # the updated sensitivities no longer predict the model: take them afresh here
            # (as MINPACK's hybrid method does when its Broyden updates fail)
            progress("  two steps rejected: sensitivities taken again at the current point")
            jac, updated, rejected, radius = forward_difference_jacobian(evaluate, s, r, step), False, 0, 0.1
        lo, hi = np.maximum(-s, -radius), np.minimum(1.0 - s, radius)
        ds = linearised_step(jac, r, lo, hi, objective)
        if np.linalg.norm(ds) < 1e-3:
            break  # the bounds or a stationary point stop the descent
        (r_new,) = evaluate([s + ds], "step")
        modelled = bool(np.all(np.isfinite(r_new)))  # NaN: no model there (parts that no longer fit)
        if modelled:
            jac += np.outer(r_new - r - jac @ ds, ds) / (ds @ ds)  # Broyden's rank-one update
            updated = True
        accepted = modelled and objective_value(r_new, objective) < objective_value(r, objective)
        history[-1]["accepted"] = accepted
        if accepted:
            s, r, radius, rejected = s + ds, r_new, min(2.0 * radius, 0.5), 0
        else:
            radius, rejected = radius / 4.0, rejected + 1
    return LeastSquaresFit(lower + s * span, r, jac, history)


# ---------------------------------------------------------------------------------------------
# The parametric wheelset
# ---------------------------------------------------------------------------------------------
def apply_values(dimensions, brake_discs, values: dict[str, float]):
    """(dimensions, brake_discs) with the named fields replaced (each name in one of the two)."""
    dim_names = {f.name for f in fields(dimensions)}
    dims = replace(dimensions, **{k: v for k, v in values.items() if k in dim_names})
    discs = replace(brake_discs, **{k: v for k, v in values.items() if k not in dim_names})
    return dims, discs


def solve_families(mesh, count: int, solver: str = "embedded", progress=print) -> list[tuple[str, float, int]]:
    """Free-free modes of a wheelset mesh (steel, fe2modal modes' defaults) named as in Table 1."""
    from fe2modal.eigen import Material, calculix, embedded

    material = Material(206e9, 0.3, 7850.0)
    quiet = lambda message: None  # noqa: E731
    if solver == "calculix":
        with tempfile.TemporaryDirectory() as workdir:
            modes = calculix.free_free_modes(mesh, material, count, "m", Path(workdir), progress=quiet)
    else:
        modes = embedded.free_free_modes(mesh, material, count, progress=quiet)
    return wheelset_families(mode_families(mesh, modes))


@dataclass(frozen=True)
class InvalidGeometry:
    """What WheelsetModel returns for dimensions that make no wheelset (the check's message)."""

    reason: str


@dataclass(frozen=True)
class WheelsetModel:
    """values -> (families, WheelsetMesh): the wheelset with those dimensions (name -> m, the
    others from dimensions and brake_discs) meshed and solved. Picklable, so that `fe2modal fit
    --jobs` can solve several in worker processes."""

    dimensions: object
    brake_discs: object
    profile: str
    size: float
    rim_size: float | None
    count: int
    solver: str = "embedded"

    def __call__(self, values: dict[str, float]):
        from fe2modal.mesh import WheelsetGeometryError, build_wheelset

        dims, discs = apply_values(self.dimensions, self.brake_discs, values)
        for attempt in range(MESH_ATTEMPTS):  # gmsh fails on a few geometries at a given size
            shrink = MESH_SHRINK ** attempt
            try:
                wheelset = build_wheelset(dims, profile=self.profile, size=self.size * shrink,
                                          rim_size=None if self.rim_size is None else self.rim_size * shrink,
                                          progress=lambda message: None, brake_discs=discs)
                break
            except WheelsetGeometryError as exc:
                return InvalidGeometry(str(exc)), None
            except InputError as exc:
                if "gmsh could not mesh" not in str(exc) or attempt == MESH_ATTEMPTS - 1:
                    raise
        return solve_families(wheelset.mesh, self.count, self.solver), wheelset


def solve_model(model_and_values):
    """model(values) for (model, values): what the fit's worker processes are given."""
    model, values = model_and_values
    return model(values)


def relative_residuals(families, targets, scale: np.ndarray | None = None, count: int | None = None) -> np.ndarray:
    """r_k = f_k / t_k - 1 per target, f_k the model mode of the target's type (times scale_k)."""
    found = {family: frequency for family, frequency, _ in families}
    missing = [family for family, _ in targets if family not in found]
    if missing:
        have = ", ".join(f"{f} {hz:.1f}" for f, hz, _ in families)
        raise InputError(f"the model has no {', '.join(missing)} mode among its lowest {count or 'computed'} "
                         f"modes ({have} Hz): raise --count or check the target names")
    f = np.array([found[family] for family, _ in targets])
    t = np.array([hz for _, hz in targets])
    return f * (1.0 if scale is None else scale) / t - 1.0


@dataclass
class WheelsetFit:
    """Result of fit_wheelset; the frequencies are name -> Hz of the target modes."""

    parameters: list[Parameter]
    fitted: dict[str, float]
    targets: list[tuple[str, float]]
    coarse: dict[str, float]
    fine: dict[str, float]
    fine_families: list[tuple[str, float, int]]
    order_kept: bool
    passes: list[dict]
    seconds: float
    settings: dict

    def residuals(self) -> dict[str, float]:
        """Fine-mesh f / target - 1 per target mode."""
        return {family: self.fine[family] / hz - 1.0 for family, hz in self.targets}


def fit_wheelset(targets, parameters: list[Parameter], dimensions, brake_discs, profile: str = "S1002",
                 coarse=(0.15, 0.05), fine=(0.06, None), count: int = 20, solver: str = "embedded",
                 step: float = 0.1, max_iterations: int = 8, tolerance: float = 0.005, fine_passes: int = 2,
                 fine_tolerance: float = 0.02, jobs: int = 1, objective: str = "least-squares",
                 progress=print):
    """Fit the parameters on the coarse mesh, check on the fine one, correct and refit if needed.

    targets     [(family, Hz)] in the order the model must reproduce
    parameters  resolve_parameters(...); dimensions, brake_discs: the values of everything else
    coarse, fine  (size, rim_size) of the two meshes (fe2modal.mesh.build_wheelset)
    count       modes solved (rigid ones included); solver  of the fine check
    fine_passes   fine-mesh checks at most; fine_tolerance  max |f / t - 1| that ends them
    jobs        worker processes solving the finite-difference models side by side
    objective   one of OBJECTIVES (gauss_newton)
    Returns (WheelsetFit, the fine WheelsetMesh).
    """
    if jobs <= 1:
        return _fit_wheelset(targets, parameters, dimensions, brake_discs, profile, coarse, fine, count, solver,
                             step, max_iterations, tolerance, fine_passes, fine_tolerance, map, objective, progress)
    # spawned, not forked: gmsh keeps global state that a forked child must not share
    with ProcessPoolExecutor(jobs, mp_context=multiprocessing.get_context("spawn")) as pool:
        return _fit_wheelset(targets, parameters, dimensions, brake_discs, profile, coarse, fine, count, solver,
                             step, max_iterations, tolerance, fine_passes, fine_tolerance, pool.map, objective,
                             progress)


def _fit_wheelset(targets, parameters, dimensions, brake_discs, profile, coarse, fine, count, solver, step,
                  max_iterations, tolerance, fine_passes, fine_tolerance, solve_map, objective, progress):
    """fit_wheelset with the map (built-in or a process pool's) that solves the coarse models."""
    start_time = time.perf_counter()
    names = [p.name for p in parameters]
    lower = np.array([p.lower for p in parameters])
    upper = np.array([p.upper for p in parameters])
    coarse_model = WheelsetModel(dimensions, brake_discs, profile, *coarse, count)
    fine_model = WheelsetModel(dimensions, brake_discs, profile, *fine, count, solver)
    scale = np.ones(len(targets))  # f_fine / f_coarse, the discretisation correction
    last_coarse: dict = {}  # coarse solutions by x: a refit against corrected targets reuses them

    def solve_coarse(xs):
        """The coarse models at xs not solved yet, solved by solve_map (side by side)."""
        missing = [x for x in xs if tuple(x) not in last_coarse]
        started = time.perf_counter()
        solved = solve_map(solve_model, [(coarse_model, dict(zip(names, x))) for x in missing])
        for k, (x, (families, _)) in enumerate(zip(missing, solved), 1):
            last_coarse[tuple(x)] = families
            if len(missing) > 1:
                progress(f"  coarse model {k} of {len(missing)} solved ({time.perf_counter() - started:.0f} s)")

    def residual(x):
        families = last_coarse[tuple(x)]
        if isinstance(families, InvalidGeometry):
            progress(f"  no wheelset at this step ({families.reason})")
            return np.full(len(targets), np.nan)
        return relative_residuals(families, targets, scale, count)

    def workers(function, xs):  # gauss_newton's map over residuals
        solve_coarse(xs)
        return map(function, xs)

    def fine_check(x, label):
        progress(f"fine check of the {label} (size {fine[0]}, {solver}) ...")
        values = dict(zip(names, x))
        coarse_too = [(coarse_model, values)] if tuple(x) not in last_coarse else []
        (families, wheelset), *coarse_solved = solve_map(solve_model, [(fine_model, values)] + coarse_too)
        if coarse_solved:
            last_coarse[tuple(x)] = coarse_solved[0][0]
        fine_r = relative_residuals(families, targets, None, count)
        coarse_r = relative_residuals(last_coarse[tuple(x)], targets, None, count)
        progress(f"fine check: residuals [{', '.join(f'{v * 100:+.2f}' for v in fine_r)}] %")
        # f_fine / f_coarse per target mode: the discretisation correction of the coarse model
        return families, wheelset, fine_r, (1 + fine_r) / (1 + coarse_r)

    x, jacobian = np.array([p.start for p in parameters]), None
    families, wheelset, fine_r, scale = fine_check(x, "start")
    passes = [{"x": x.tolist(), "fine_hz": [(1 + r) * hz for r, (_, hz) in zip(fine_r, targets)]}]
    for level in range(fine_passes):
        progress(f"coarse fit (pass {level + 1}; size {coarse[0]}, rim {coarse[1]}), {len(names)} dimensions, "
                 f"{len(targets)} target modes against targets / (fine/coarse ratios "
                 f"{', '.join(f'{c:.3f}' for c in scale)})")
        result = gauss_newton(residual, x, lower, upper, step, max_iterations, tolerance, jacobian, progress,
                              workers, objective)
        x, jacobian = result.x, result.jacobian
        families, wheelset, fine_r, new_scale = fine_check(x, f"pass {level + 1} result")
        coarse_f = {family: hz for family, hz, _ in last_coarse[tuple(x)]}
        passes.append({"coarse_evaluations": result.history, "x": x.tolist(), "correction": scale.tolist(),
                       "coarse_hz": [coarse_f[f] for f, _ in targets],
                       "fine_hz": [(1 + r) * hz for r, (_, hz) in zip(fine_r, targets)]})
        if np.abs(fine_r).max() <= fine_tolerance:
            break
        jacobian = jacobian * (new_scale / scale)[:, None]  # same relative sensitivities, rescaled rows
        scale = new_scale
    fine_hz = {family: hz for family, hz, _ in families}
    fit = WheelsetFit(parameters, dict(zip(names, map(float, x))), list(targets),
                      {f: coarse_f[f] for f, _ in targets}, {f: fine_hz[f] for f, _ in targets}, families,
                      order_kept(families, targets), passes, time.perf_counter() - start_time,
                      {"profile": profile, "brake_discs": brake_discs.arrangement, "coarse": list(coarse),
                       "fine": list(fine), "count": count, "solver": solver, "step": step,
                       "max_iterations": max_iterations, "tolerance": tolerance,
                       "fine_passes": fine_passes, "fine_tolerance": fine_tolerance, "objective": objective})
    return fit, wheelset


# ---------------------------------------------------------------------------------------------
# Report
# ---------------------------------------------------------------------------------------------
def dimension_rows(fit: WheelsetFit) -> list[dict]:
    """One row per fitted dimension: from -> to (mm), bounds, change, reason for the bounds."""
    return [{"dimension": p.name, "from_mm": p.start * 1e3, "to_mm": fit.fitted[p.name] * 1e3,
             "change_mm": (fit.fitted[p.name] - p.start) * 1e3, "lower_mm": p.lower * 1e3,
             "upper_mm": p.upper * 1e3, "at_bound": bool(np.isclose(fit.fitted[p.name], [p.lower, p.upper],
                                                                    rtol=0, atol=1e-6 * (p.upper - p.lower)).any()),
             "bounds_reason": p.reason} for p in fit.parameters]


def mode_rows(fit: WheelsetFit) -> list[dict]:
    """One row per target mode: target, coarse and fine frequency, fine residual (%)."""
    residuals = fit.residuals()
    members = {family: n for family, _, n in fit.fine_families}
    return [{"mode": family, "members": members.get(family, 0), "target_hz": hz, "coarse_hz": fit.coarse[family],
             "fine_hz": fit.fine[family], "residual_pct": residuals[family] * 100} for family, hz in fit.targets]


def _write_atomic(path: Path, text: str) -> None:
    tmp = path.with_name(path.name + ".tmp")
    tmp.write_text(text)
    os.replace(tmp, path)


def _csv(rows: list[dict]) -> str:
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=list(rows[0]), lineterminator="\n")
    writer.writeheader()
    writer.writerows(rows)
    return buffer.getvalue()


def report_paths(mesh_path: Path) -> dict[str, Path]:
    """The report files written beside the fitted mesh MESH.inp: MESH.fit.json, MESH.fit-dimensions.csv,
    MESH.fit-modes.csv."""
    stem = mesh_path.with_suffix("")
    return {"json": Path(f"{stem}.fit.json"), "dimensions": Path(f"{stem}.fit-dimensions.csv"),
            "modes": Path(f"{stem}.fit-modes.csv")}


def fit_log_path(mesh_path: Path) -> Path:
    """MESH.fit.log beside the fitted mesh MESH.inp: every line the fit printed, written as it
    goes (what is left of a fit that stopped)."""
    return Path(f"{mesh_path.with_suffix('')}.fit.log")


def write_report(mesh_path: Path, fit: WheelsetFit) -> dict[str, Path]:
    """Write the fit's report files (report_paths) and return them."""
    paths = report_paths(mesh_path)
    document = {"calibrated": "dimensions CALIBRATED to the target frequencies by fe2modal fit, not predicted",
                "dimensions": dimension_rows(fit), "modes": mode_rows(fit), "order_kept": fit.order_kept,
                "fine_families": [{"mode": f, "frequency_hz": hz, "members": n} for f, hz, n in fit.fine_families],
                "fitted_m": fit.fitted, "settings": fit.settings, "seconds": fit.seconds, "passes": fit.passes}
    _write_atomic(paths["json"], json.dumps(document, indent=2) + "\n")
    _write_atomic(paths["dimensions"], _csv(dimension_rows(fit)))
    _write_atomic(paths["modes"], _csv(mode_rows(fit)))
    return paths


def report_text(fit: WheelsetFit) -> str:
    """The report as printed by `fe2modal fit`."""
    lines = ["dimension                   from mm     to mm   bounds mm", ]
    for row in dimension_rows(fit):
        flag = "  (at bound)" if row["at_bound"] else ""
        lines.append(f"{row['dimension']:26s} {row['from_mm']:8.2f}  {row['to_mm']:8.2f}   "
                     f"{row['lower_mm']:.1f}..{row['upper_mm']:.1f}{flag}")
    lines += ["", "mode            target Hz  coarse Hz   fine Hz  residual"]
    for row in mode_rows(fit):
        lines.append(f"{row['mode']:14s} {row['target_hz']:10.2f} {row['coarse_hz']:10.2f} {row['fine_hz']:9.2f}"
                     f"  {row['residual_pct']:+6.2f} %")
    lines.append(f"\ntarget modes in the targets' order on the fine mesh: {'yes' if fit.order_kept else 'NO'}; "
                 f"{sum(len(p.get('coarse_evaluations', [])) for p in fit.passes)} coarse and {len(fit.passes)} fine "
                 f"solutions, {fit.seconds:.0f} s")
    return "\n".join(lines)
