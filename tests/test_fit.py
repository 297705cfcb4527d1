"""FE model updating (fe2modal.fit): a tube's length and bore recovered from its bending and
torsion frequencies given by theory nobody here wrote; bad targets and bounds; the
paper-table1 preset against the paper's Table 1 through mesh, modes, convert and inspect."""

import json
from dataclasses import dataclass

import numpy as np
import pytest
from click.testing import CliRunner

from fe2modal.cli import main
from fe2modal.eigen import embedded
from flexwheelset.errors import InputError
from fe2modal.fit import (PAPER_TABLE_1, Parameter, WheelsetModel, check_targets, gauss_newton, mode_families,
                          order_kept, read_targets, relative_residuals, resolve_parameters)
from fe2modal.mesh import PRESETS, BrakeDiscs, Preset, WheelsetDimensions
from tests._meshing import hollow_cylinder_mesh
from tests.test_eigen import STEEL, timoshenko_free_free_hz

R_OUT = 0.10  # m, held; the tube of tests/test_eigen.py: L 1.0, bore radius 0.04


def torsion_hz(length):
    """First free-free torsion of a circular shaft, f = (1 / 2L) sqrt(G / rho) (exact)."""
    shear = STEEL.youngs_modulus / (2 * (1 + STEEL.poisson_ratio))
    return np.sqrt(shear / STEEL.density) / (2 * length)


def test_tube_length_and_bore_recovered():
    """From a start 10 % long and 25 % thin in the bore, the fit returns the tube whose 1st
    bending (Timoshenko, Cowper's shear coefficient) and 1st torsion (exact) the targets are:
    length within 0.2 % (torsion, f ~ 1 / L, comes out of tet10 within 0.1 %), bore radius within
    5 %: the FE bending sits 0.3-0.8 % above Timoshenko (tests/test_eigen.py) and varies only as
    (r_out^2 + r_in^2)^(1/2) with the bore, d ln f / d ln r_in = 0.14, so 0.5 % in frequency is
    3.5 % in bore radius. Measured: L 0.99996 m, r_in 38.64 mm (-3.4 %), 7 model solutions."""
    length, r_in = 1.0, 0.04
    targets = [("1st bending", timoshenko_free_free_hz(length, R_OUT, r_in, STEEL, 1)[0]),
               ("1st torsion", torsion_hz(length))]

    def residual(x):
        mesh = hollow_cylinder_mesh(x[0], R_OUT, x[1], size=0.05)
        modes = embedded.free_free_modes(mesh, STEEL, 12, progress=lambda message: None)  # b1 pair, torsion, b2 pair
        return relative_residuals(mode_families(mesh, modes), targets)

    fit = gauss_newton(residual, [1.1, 0.03], [0.8, 0.02], [1.3, 0.07], tolerance=5e-4, max_iterations=8,
                       progress=lambda message: None)
    assert fit.x[0] == pytest.approx(length, rel=0.002)
    assert fit.x[1] == pytest.approx(r_in, rel=0.05)
    assert np.abs(fit.residuals).max() < 0.003
    assert len(fit.history) <= 3 + 8  # start, two sensitivities, at most 8 steps


def test_bounds_hold_when_the_target_lies_outside():
    """A target the bounds cannot reach ends at the bound, never beyond it (linear model r = x - 2
    on [0, 1]: the best admissible x is 1)."""
    fit = gauss_newton(lambda x: np.array([x[0] - 2.0]), [0.5], [0.0], [1.0], progress=lambda message: None)
    assert fit.x[0] == pytest.approx(1.0, abs=1e-9)


def test_least_squares_and_minimax_objectives():
    """Three residuals x - 1, x - 2, x - 4 of one parameter on [0, 10]: least squares puts x at
    their mean, 7/3; minimax at the middle of the extremes, 2.5, where the largest residual
    is 1.5, the least any x gives (exact for a linear model, up to the solvers' round-off)."""
    def residual(x):
        return x[0] - np.array([1.0, 2.0, 4.0])

    squares = gauss_newton(residual, [5.0], [0.0], [10.0], tolerance=0.0, progress=lambda message: None)
    minimax = gauss_newton(residual, [5.0], [0.0], [10.0], tolerance=0.0, objective="minimax",
                           progress=lambda message: None)
    assert squares.x[0] == pytest.approx(7 / 3, abs=1e-6)
    assert minimax.x[0] == pytest.approx(2.5, abs=1e-6)
    assert np.abs(minimax.residuals).max() == pytest.approx(1.5, abs=1e-6)


def test_a_step_where_no_model_exists_is_rejected():
    """r = x - 2 on [0, 1], but no model (NaN) above x = 0.7, as when the dimensions of a step
    make no wheelset: the step is rejected and the trust region shrinks (after two rejections
    the sensitivities are taken afresh, the forward difference then from the other side); the
    fit ends inside the valid region, as close to its edge as the shrinking steps get, and does
    not abort. With no model on either side of a finite-difference step it is a clear error."""
    def residual(x):
        return np.array([np.nan if x[0] > 0.7 else x[0] - 2.0])

    fit = gauss_newton(residual, [0.5], [0.0], [1.0], max_iterations=12, progress=lambda message: None)
    assert 0.6 < fit.x[0] <= 0.7
    assert any(e.get("accepted") is False for e in fit.history)
    with pytest.raises(InputError, match="either side of the finite-difference step"):
        gauss_newton(lambda x: np.array([np.nan if abs(x[0] - 0.65) > 0.04 else x[0] - 2.0]), [0.65], [0.0],
                     [1.0], progress=lambda message: None)


def test_start_dimensions_from_an_earlier_fit(tmp_path):
    """--start reads an earlier fit's report ("fitted_m") or a plain object; a name that is no
    dimension, a value that is no number and a file that is no JSON are errors naming the file."""
    from fe2modal.fit import read_start

    report = tmp_path / "a.fit.json"
    report.write_text(json.dumps({"fitted_m": {"web_thickness_rim": 0.03, "wheel_disc_band_width": 0.008}}))
    assert read_start(report, WheelsetDimensions, BrakeDiscs) == {"web_thickness_rim": 0.03,
                                                                  "wheel_disc_band_width": 0.008}
    plain = tmp_path / "p.json"
    plain.write_text('{"hub_length": 0.19}')
    assert read_start(plain, WheelsetDimensions, BrakeDiscs) == {"hub_length": 0.19}
    for text, message in (('{"arrangement": 1.0}', "'arrangement' is not a wheelset dimension"),
                          ('{"web_offset": "thin"}', "web_offset = 'thin', expected a number"),
                          ('[1, 2]', "expected a fit report"), ("{nope", "cannot read it as JSON")):
        plain.write_text(text)
        with pytest.raises(InputError, match=f"--start {plain}") as error:
            read_start(plain, WheelsetDimensions, BrakeDiscs)
        assert message in str(error.value)


def test_a_fillet_that_does_not_fit_is_no_wheelset():
    """A 200 mm rim fillet on a 70 mm rim passes the dimension checks but cannot be drawn: the
    mesher says which corner and why (WheelsetGeometryError, an InputError), and the fit's
    model returns InvalidGeometry for it instead of ending the fit."""
    from fe2modal.fit import InvalidGeometry
    from fe2modal.mesh import WheelsetGeometryError, build_wheelset

    dimensions, discs = WheelsetDimensions(rim_fillet_radius=0.2), BrakeDiscs("none")
    with pytest.raises(WheelsetGeometryError, match="fillet of radius 200.0 mm does not fit"):
        build_wheelset(dimensions, brake_discs=discs, progress=lambda message: None)
    families, mesh = WheelsetModel(WheelsetDimensions(), discs, "S1002", 0.15, 0.05, 20)({"rim_fillet_radius": 0.2})
    assert isinstance(families, InvalidGeometry) and "does not fit" in families.reason and mesh is None


def test_modes_paired_by_type_not_index():
    """The residual of a target comes from the mode of its type wherever it sits in the list,
    and a missing type is a clear error."""
    families = [("1st torsion", 75.0, 1), ("1st bending", 95.0, 2), ("1st umbrella", 270.0, 1)]
    r = relative_residuals(families, [("1st umbrella", 300.0), ("1st bending", 100.0)])
    np.testing.assert_allclose(r, [-0.1, -0.05])
    assert order_kept(families, [("1st bending", 1), ("1st umbrella", 1)])
    assert not order_kept(families, [("1st umbrella", 1), ("1st bending", 1)])
    with pytest.raises(InputError, match="no 2nd bending mode"):
        relative_residuals(families, [("2nd bending", 185.0)])


def test_bad_targets_and_bounds_are_clear_errors(tmp_path):
    with pytest.raises(InputError, match="not a mode type"):
        check_targets([("bending", 92.0)], "t.csv")
    with pytest.raises(InputError, match="positive"):
        check_targets([("1st bending", -92.0)], "t.csv")
    with pytest.raises(InputError, match="given twice"):
        check_targets([("1st bending", 92.0), ("1st  Bending", 93.0)], "t.csv")
    bad = tmp_path / "t.csv"
    bad.write_text("mode,hz\n1st bending,92\n")
    with pytest.raises(InputError, match="t.csv: expected a CSV with a header line"):
        read_targets(str(bad))
    good = tmp_path / "t.json"
    good.write_text(json.dumps({"1st bending": 92.0, "2nd umbrella": 474.7}))
    assert read_targets(str(good)) == [("1st bending", 92.0), ("2nd umbrella", 474.7)]
    assert read_targets("paper-table1") == list(PAPER_TABLE_1)
    bounds = {"web_thickness_rim": (0.020, 0.040, "why")}
    start = {"web_thickness_rim": 0.028, "wheel_diameter": 0.92}
    with pytest.raises(InputError, match="wheel_diameter: not an assumed dimension"):
        resolve_parameters(["wheel_diameter"], start, bounds)
    with pytest.raises(InputError, match="outside the physical bounds 0.02..0.04"):
        resolve_parameters(["web_thickness_rim"], start, bounds, {"web_thickness_rim": (0.015, 0.030)})
    with pytest.raises(InputError, match="lower bound must be below"):
        resolve_parameters(["web_thickness_rim"], start, bounds, {"web_thickness_rim": (0.030, 0.025)})
    with pytest.raises(InputError, match="start value 0.028 m lies outside"):
        resolve_parameters(["web_thickness_rim"], start, bounds, {"web_thickness_rim": (0.030, 0.035)})
    assert resolve_parameters(["web_thickness_rim"], start, bounds) == [
        Parameter("web_thickness_rim", 0.028, 0.020, 0.040, "why")]


def test_fit_command_rejects_bad_input_before_meshing(tmp_path):
    """Bad options stop `fe2modal fit` with a message and no file written."""
    out = tmp_path / "w.inp"
    for args, message in [(["--target", "2nd bending"], "expected FAMILY=HZ"),
                          (["--targets", str(tmp_path / "none.csv")], "neither a file nor one of paper-table1"),
                          (["--targets", "paper-table1", "--vary", "wheel_diameter"], "not an assumed dimension"),
                          (["--targets", "paper-table1", "--bound", "axle_bore_diameter=0.05,0.2"],
                           "outside the physical bounds"),
                          (["--targets", "paper-table1", "--bound", "hub_length=0.17,0.19"], "not among the dimensions"),
                          ([], "no target frequencies")]:
        result = CliRunner().invoke(main, ["fit", "-o", str(out), *args])
        assert result.exit_code == 1 and message in result.output, (args, result.output)
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("name", sorted(PRESETS))
def test_preset_dimensions_lie_within_the_physical_bounds(name):
    """Every dimension a preset changed from the default is an assumed one and lies within its
    stated bounds; the preset makes a valid wheelset and says it is CALIBRATED."""
    from fe2modal.fit import assumed_bounds

    preset = PRESETS[name]
    bounds = assumed_bounds(WheelsetDimensions, BrakeDiscs)
    changed = {**{k: v for k, v in preset.dimensions.__dict__.items() if v != getattr(WheelsetDimensions(), k)},
               **{k: v for k, v in preset.brake_discs.__dict__.items() if v != getattr(BrakeDiscs(), k)}}
    assert changed
    for name, value in changed.items():
        lower, upper, _ = bounds[name]
        assert lower <= value <= upper, name
    preset.dimensions.check()
    preset.brake_discs.check(preset.dimensions)
    assert "CALIBRATED" in preset.label


#: The band the stored paper-table1 preset reaches through the whole chain: the best minimax
#: fit within the stated bounds (docs/model-updating.md), plus 0.5 points for the CalculiX
#: solution and the chain against the embedded solver of the fit (0.1 % measured).
PAPER_TABLE1_BAND = 0.069  # largest |f / t - 1| of the fit's fine check (6.86 %)
PAPER_TABLE1_REACHED = PAPER_TABLE1_BAND + 0.005


@pytest.fixture(scope="module")
def paper_table1_chain(tmp_path_factory):
    """`fe2modal mesh --preset paper-table1`, `modes`, `convert`, `inspect --json` (several
    minutes on 2 cores): the inspect record and the first Table 1 families of the body."""
    from fe2modal.eigen import calculix
    from fe2modal.fit import families_from_labels, paper_families

    if "paper-table1" not in PRESETS:
        pytest.skip("the paper-table1 preset is not stored: docs/model-updating.md gives the fit command")
    tmp_path = tmp_path_factory.mktemp("paper-table1")
    deck, body = tmp_path / "w.inp", tmp_path / "w.h5"
    modes = tmp_path / ("w.modes.frd" if calculix.ccx_executable() else "w.modes.h5")
    runner = CliRunner()
    for args in (["mesh", "--preset", "paper-table1", "-o", str(deck)],
                 ["modes", str(deck), "--count", "20", "-o", str(modes)],
                 ["convert", str(deck), str(modes), "-o", str(body), "--modes", "14"]):
        result = runner.invoke(main, args)
        assert result.exit_code == 0, (args, result.output)
    data = json.loads(runner.invoke(main, ["inspect", str(body), "--json"]).output)
    return data, paper_families(families_from_labels(data["frequencies_hz"], data["mode_labels"]))[:len(PAPER_TABLE_1)]


@pytest.mark.slow
def test_preset_paper_table1_through_modes_convert_inspect(paper_table1_chain):
    """The preset through mesh, modes, convert and inspect: the 8 bending and umbrella modes in
    Table 1's order (pairs as pairs), each within the band the fit reached (PAPER_TABLE1_REACHED).
    CALIBRATED: the dimensions were fitted to these numbers, so this checks the fit and the
    chain, not a prediction; the body says so in its provenance."""
    data, paper = paper_table1_chain
    assert "CALIBRATED" in data["provenance"]["mesh_title"]
    assert [f for f, _, _ in paper] == [f for f, _ in PAPER_TABLE_1]
    assert [n for _, _, n in paper] == [2, 2, 1, 2, 1]
    np.testing.assert_allclose([hz for _, hz, _ in paper], [hz for _, hz in PAPER_TABLE_1], rtol=PAPER_TABLE1_REACHED)


@pytest.mark.slow
@pytest.mark.xfail(strict=True, reason="within the stated physical bounds the best minimax fit leaves the "
                   "modes 5.4-6.9 % off Table 1 (docs/model-updating.md)")
def test_preset_paper_table1_within_5_percent(paper_table1_chain):
    """The requirement: each of the 8 modes within 5 % of Table 1. Not reached (strict xfail, so
    that a preset that reaches it makes this test fail until the xfail is removed)."""
    _, paper = paper_table1_chain
    np.testing.assert_allclose([hz for _, hz, _ in paper], [hz for _, hz in PAPER_TABLE_1], rtol=0.05)


def test_mesh_preset_takes_the_preset_and_explicit_options_override(monkeypatch, tmp_path):
    """`mesh --preset NAME` meshes the preset's dimensions and discs; a dimension given on
    the command line replaces the preset's value; the deck's heading carries the CALIBRATED label
    and `convert` reads it back (deck_title)."""
    import fe2modal.commands.mesh as mesh_command
    from fe2modal.convert import deck_title

    seen = {}

    def fake_build(dimensions, brake_discs, **options):
        seen.update(dimensions=dimensions, brake_discs=brake_discs)
        raise InputError("stop before meshing")

    monkeypatch.setattr(mesh_command, "build_wheelset", lambda d, **kw: fake_build(d, kw.pop("brake_discs"), **kw))
    preset = Preset(WheelsetDimensions(web_thickness_rim=0.031), BrakeDiscs(wheel_disc_band_width=0.01),
                    "test wheelset CALIBRATED to nothing")
    monkeypatch.setitem(PRESETS, "test-preset", preset)
    result = CliRunner().invoke(main, ["mesh", "--preset", "test-preset", "--hub-length", "0.19",
                                       "-o", str(tmp_path / "w.inp")])
    assert "stop before meshing" in result.output
    assert seen["dimensions"].hub_length == 0.19
    assert seen["dimensions"].web_thickness_rim == preset.dimensions.web_thickness_rim
    assert seen["brake_discs"] == preset.brake_discs
    deck = tmp_path / "t.inp"
    deck.write_text(f"** comment\n*HEADING\n{preset.label}\n*NODE\n1, 0, 0, 0\n")
    assert "CALIBRATED" in deck_title(deck)
    deck.write_text("*NODE\n1, 0, 0, 0\n")
    assert deck_title(deck) == ""
    unknown = CliRunner().invoke(main, ["mesh", "--preset", "nope", "-o", str(tmp_path / "w.inp")])
    assert unknown.exit_code == 1 and "--preset nope: unknown" in unknown.output


# The stand-in of test_fit_command_with_a_stand_in_model: fine frequencies linear in the web and
# bore dimensions (f = f0 (1 + A dx)), the coarse model (size > 0.1) stiffer by fixed factors up
# to 20 % as the real coarse mesh is. Module level, so that --jobs can send it to worker processes.
STAND_IN_NAMES = ("web_thickness_rim", "axle_bore_diameter")
STAND_IN_X0 = np.array([0.028, 0.065])
STAND_IN_F0 = np.array([94.8, 163.2, 268.6, 335.4, 411.3])
STAND_IN_A = np.array([[2.0, -1.0], [10.0, -2.0], [12.0, 4.0], [12.0, -3.0], [12.0, 8.0]])  # per m x 1000
STAND_IN_STIFFER = np.array([1.01, 1.04, 1.15, 1.08, 1.20])
FAMILIES = ("1st bending", "2nd bending", "1st umbrella", "3rd bending", "2nd umbrella")


@dataclass(frozen=True)
class LinearStandIn(WheelsetModel):
    """Stands in for WheelsetModel (its constructor, another call)."""

    def __call__(self, values):
        import meshio

        from fe2modal.mesh import WheelsetMesh

        x = np.array([values[n] for n in STAND_IN_NAMES])
        f = STAND_IN_F0 * (1 + STAND_IN_A @ (x - STAND_IN_X0)) * (STAND_IN_STIFFER if self.size > 0.1 else 1.0)
        listed = [("1st torsion", 75.0, 1)] + [(n, hz, 1 if "umbrella" in n else 2) for n, hz in zip(FAMILIES, f)]
        tet = meshio.Mesh(np.vstack([np.eye(3), np.zeros(3), np.full((6, 3), 0.25)]),
                          [("tetra10", np.arange(10)[None, :])])
        return sorted(listed, key=lambda e: e[1]), WheelsetMesh(tet, {}, {}, 1.0)


@dataclass(frozen=True)
class StoppingStandIn(LinearStandIn):
    """LinearStandIn that fails as soon as the web thickness leaves its start value."""

    def __call__(self, values):
        if values["web_thickness_rim"] != STAND_IN_X0[0]:
            raise RuntimeError("the solver died")
        return super().__call__(values)


def test_a_stopped_fit_leaves_its_log(monkeypatch, tmp_path):
    """A fit that stops midway (here the model fails at the first finite difference) leaves
    OUTPUT.fit.log with every line printed so far and the reason it stopped."""
    import fe2modal.fit as fit_module

    monkeypatch.setattr(fit_module, "WheelsetModel", StoppingStandIn)
    out = tmp_path / "fitted.inp"
    result = CliRunner().invoke(main, ["fit", "--target", "1st bending=95", "-o", str(out), "--vary",
                                       STAND_IN_NAMES[0], "--vary", STAND_IN_NAMES[1], "--jobs", "1"])
    assert result.exit_code != 0
    log = (tmp_path / "fitted.fit.log").read_text()
    assert "fine check: residuals" in log and "start: x = " in log
    assert log.rstrip().endswith("stopped before the end: RuntimeError: the solver died")
    assert not out.exists() and not (tmp_path / "fitted.fit.json").exists()


@pytest.mark.parametrize("jobs", ["1", "2"])
def test_fit_command_with_a_stand_in_model(monkeypatch, tmp_path, jobs):
    """The whole `fe2modal fit` path (coarse fit, fine check, fine/coarse correction, report
    files, deck) on LinearStandIn for the mesher and eigen-solver. The fit must land on the fine
    model's exact solution (to 0.05 %), which needs the correction: the coarse model alone would
    be 20 % off. With --jobs 2 the models are solved in worker processes and every model
    solution of the record is the same as in one process."""
    import csv

    import fe2modal.fit as fit_module

    truth = STAND_IN_X0 + np.array([0.004, 0.015])
    targets = STAND_IN_F0 * (1 + STAND_IN_A @ (truth - STAND_IN_X0))
    monkeypatch.setattr(fit_module, "WheelsetModel", LinearStandIn)
    target_file = tmp_path / "targets.csv"
    target_file.write_text("family,frequency_hz\n" + "".join(f"{n},{t}\n" for n, t in zip(FAMILIES, targets)))
    out = tmp_path / "fitted.inp"
    result = CliRunner().invoke(main, ["fit", "--targets", str(target_file), "-o", str(out),
                                       "--vary", STAND_IN_NAMES[0], "--vary", STAND_IN_NAMES[1],
                                       "--tolerance", "1e-5", "--fine-tolerance", "5e-4", "--jobs", jobs])
    assert result.exit_code == 0, result.output
    report = json.loads((tmp_path / "fitted.fit.json").read_text())
    fitted = np.array([report["fitted_m"][n] for n in STAND_IN_NAMES])
    np.testing.assert_allclose(fitted, truth, rtol=5e-4)
    assert report["order_kept"] is True
    rows = list(csv.DictReader((tmp_path / "fitted.fit-modes.csv").open()))
    assert [r["mode"] for r in rows] == list(FAMILIES)
    assert max(abs(float(r["residual_pct"])) for r in rows) < 0.05
    dims = list(csv.DictReader((tmp_path / "fitted.fit-dimensions.csv").open()))
    assert [float(d["from_mm"]) for d in dims] == pytest.approx([28.0, 65.0])
    assert "CALIBRATED" in out.read_text().splitlines()[1]
    assert "2nd umbrella" in result.output and "residual" in result.output
    assert "coarse fit (pass 1" in (tmp_path / "fitted.fit.log").read_text()
    evaluations = [e for p in report["passes"][1:] for e in p["coarse_evaluations"]]
    assert len(evaluations) >= 3 and all(set(e) >= {"kind", "x", "residuals"} for e in evaluations)
    if jobs == "2":  # the same model solutions, in the same order, as in one process
        serial = tmp_path / "serial"
        again = CliRunner().invoke(main, ["fit", "--targets", str(target_file), "-o", str(serial / "fitted.inp"),
                                          "--vary", STAND_IN_NAMES[0], "--vary", STAND_IN_NAMES[1],
                                          "--tolerance", "1e-5", "--fine-tolerance", "5e-4", "--jobs", "1"])
        assert again.exit_code == 0, again.output
        serial_report = json.loads((serial / "fitted.fit.json").read_text())
        assert serial_report["passes"] == report["passes"]
