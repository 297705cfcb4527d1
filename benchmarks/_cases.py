"""What the vehicle benchmarks (vehicle.py, step.py) share: the preset car's case file, the
reference wheelset of meshes/ as a flexible body, and the options that choose them."""

from pathlib import Path

from fe2modal.convert import ConvertOptions, build_body
from flexwheelset.body import read_body, write_body
from flexwheelset.errors import InputError
from solver.case import load_case
from solver.dynamics.case import RunCase

ROOT = Path(__file__).resolve().parents[1]
#: The preset car at 350 km/h on the Chinese spectrum.
CASE = ROOT / "cases" / "examples" / "crh380a_spectrum.toml"
MESHES = ROOT / "meshes"


def add_case_arguments(parser, case_help, model_help):
    """--case, --model and --body of a vehicle benchmark."""
    parser.add_argument("--case", type=Path, default=CASE, help=case_help)
    parser.add_argument("--model", choices=("rigid", "flexible"), default="rigid",
                        help=model_help)
    parser.add_argument("--body", type=Path,
                        help="body file of the flexible wheelset (default: built from meshes/)")


def checked_case(parser, path):
    """The case file ``path``, resolved; a usage error of ``parser`` naming what is wrong
    when it does not load (before anything is compiled)."""
    case = path.resolve()
    try:
        load_case(case, RunCase, [])
    except InputError as error:
        parser.error(str(error))
    return case


def same_body(body):
    """Case options that give the wheelsets the nominal rolling radius, mass and inertia of
    the body file ``body`` (for both models, so that runs differ only in the model)."""
    return [f"vehicle.wheel_radius_m={read_body(body).nominal_radius!r}",
            f"wheelset.body={Path(body).resolve()}"]


def build_reference_body(folder):
    """The body file of the reference wheelset of meshes/ in ``folder``, built as
    `fe2modal convert meshes/wheelset.inp meshes/wheelset.modes.h5` with its defaults does."""
    path = Path(folder) / "wheelset.body.h5"
    write_body(path, build_body(MESHES / "wheelset.inp", MESHES / "wheelset.modes.h5",
                                ConvertOptions()))
    return path
