"""The wheelset models "flexible" (the deformation turns with the spin, the FFRF body of Sun et
al. 2024) and "flexible-nonrotating" (it stands in the yaw-roll frame; docs/wheelset-models.md).

References that are not the code: the free-free frequencies of an independent beam model
(tests/rotor_bodies.py, scipy eigh) and of the FE eigen solve of the reference wheelset (the
body file's, from meshes/wheelset.modes.h5); conservation of the energy of a Lagrangian
system whose kinetic energy is quadratic in the rates (Lanczos, The Variational Principles of
Mechanics, ch. V.8); and, at zero spin, the rotating model, from which the nonrotating one
differs by terms proportional to the spin only.
"""

import json

import numpy as np
import pytest
from click.testing import CliRunner
from scipy.integrate import solve_ivp

from flexwheelset.body import write_body
from rotor_bodies import two_disc_rotor
from solver.case import load_case
from solver.cli import main
from solver.dynamics.case import RunCase
from solver.dynamics.integrators.common import PART_ALL
from solver.dynamics.run import prepare_run
from solver.dynamics.system import evaluate_system
from solver.flexible.ffrf import modal_elastic_force, prepare_ffrf, standing_inertia
from tests.test_flexible_run import _case


@pytest.fixture(scope="module")
def rotor_file(tmp_path_factory):
    path = tmp_path_factory.mktemp("models") / "two_disc.h5"
    _, body = two_disc_rotor(n_modes=5)
    write_body(path, body)
    return path


def _campbell(path, model):
    result = CliRunner().invoke(main, ["campbell", str(path), "--speeds-kmh", "0:400:100", "--json",
                                       "--model", model])
    assert result.exit_code == 0, result.output
    return json.loads(result.output)


def _lines(data):
    """Per line of the diagram: its frequency lists (one, or forward and backward)."""
    return [[w[k] for k in ("frequency_hz", "forward_hz", "backward_hz") if k in w]
            for w in data["whirl"]]


def test_nonrotating_campbell_lines_are_flat_at_the_free_free_frequencies(rotor_file):
    """The two-disc rotor (beam model, free-free frequencies from scipy eigh): with the
    deformation standing every line is its at-rest frequency at every speed 0..400 km/h
    (1e-6 Hz, the JSON rounding; the rigid-elastic coupling of mass-orthogonal free-free modes
    is zero), while the rotating model's bending pairs split by more than 1 Hz at 400 km/h."""
    _, body = two_disc_rotor(n_modes=5)
    at_rest = [[body.frequencies_hz[0]], [body.frequencies_hz[1]] * 2, [body.frequencies_hz[3]] * 2]
    standing = _campbell(rotor_file, "flexible-nonrotating")
    assert standing["model"] == "flexible-nonrotating"
    for lists, expected in zip(_lines(standing), at_rest):
        for values, f0 in zip(lists, expected):
            np.testing.assert_allclose(values, f0, atol=1e-6)
    rotating = _lines(_campbell(rotor_file, "flexible"))
    for forward, backward in rotating[1:]:
        assert forward[-1] - backward[-1] > 1.0


@pytest.mark.slow
def test_nonrotating_campbell_of_the_reference_wheelset_is_its_fe_frequencies(body_file):
    """The reference wheelset: the nonrotating lines are the FE eigen solve's frequencies (the
    body file's, 1e-6 Hz, the JSON rounding) at every speed 0..400 km/h."""
    from flexwheelset.body import read_body

    frequencies = read_body(body_file).frequencies_hz
    lines = [v for lists in _lines(_campbell(body_file, "flexible-nonrotating")) for v in lists]
    np.testing.assert_allclose(sorted(v[0] for v in lines), sorted(frequencies), atol=1e-6)
    for v in lines:
        assert np.ptp(v) < 1e-6


def test_the_standing_model_conserves_its_energy():
    """The free two-disc rotor, undamped, spinning at 100 rad/s while it rolls, yaws and
    vibrates in all its modes: integrated from the standing model's M(x) and quadratic
    velocity vector (solver.flexible.ffrf.standing_inertia), its energy 1/2 x_dot^T M x_dot +
    1/2 q^T K q stays constant to 1e-7 of itself over 0.05 s (RK45 at rtol 1e-10; a quadratic
    velocity vector inconsistent with M, e.g. one spin term kept, drifts by percent)."""
    _, rotor = two_disc_rotor(n_modes=5)
    body = prepare_ffrf(rotor, damping_ratio=0.0, rotating=False)
    size = 11
    a, g = np.zeros((3, 3)), np.zeros((3, 3))
    mass, qv, elastic = np.zeros((size, size)), np.zeros(size), np.zeros(size - 6)

    def rates(_, y):
        x, xdot = y[:size], y[size:]
        standing_inertia(body, x, xdot, a, g, mass, qv, True)
        modal_elastic_force(body, x[6:], xdot[6:], xdot[4], elastic)
        force = qv.copy()
        force[6:] += elastic
        return np.concatenate([xdot, np.linalg.solve(mass, force)])

    def energy(y):
        x, xdot = y[:size], y[size:]
        standing_inertia(body, x, xdot, a, g, mass, qv, True)
        return 0.5 * xdot @ mass @ xdot + 0.5 * np.sum(body.modal_stiffness * x[6:] ** 2)

    x0 = np.r_[0.0, 0.0, 0.0, 0.01, 0.3, -0.02, 1e-3 * np.arange(1, 6)]
    v0 = np.r_[0.1, -0.05, 0.02, 0.5, 100.0, -0.8, 0.3 * np.ones(5)]
    y0 = np.r_[x0, v0]
    solution = solve_ivp(rates, (0.0, 0.05), y0, rtol=1e-10, atol=1e-12, dense_output=False)
    assert solution.success
    e0 = energy(y0)
    drift = max(abs(energy(y) - e0) for y in solution.y.T)
    assert drift < 1e-7 * e0


def test_at_zero_spin_both_flexible_models_give_the_same_forces(body_file, tmp_path):
    """The rig with the reference wheelset settled on the rails, the speed and the spin set to
    zero: at rest the generalized forces (contact through the grid, modal elastic forces,
    gravity) and the mass matrix of the two models agree to round-off (1e-9 of the largest
    force; the spin row and column of the mass matrix differ by the deformation's share of
    the axle inertia, which the nonrotating model leaves out); with rates of every coordinate
    but the spin, every force but the spin's still agrees."""
    systems = []
    for model in ("flexible", "flexible-nonrotating"):
        path = _case(tmp_path, body_file, name=model)
        prepared = prepare_run(load_case(path, RunCase, [f'wheelset.model="{model}"']).value)
        systems.append(prepared.system)
    q = systems[0].q0.copy()
    n = q.size
    spin = next(k for k, name in enumerate(systems[0].coordinate_names) if name.endswith(".spin"))
    q[spin] = 0.0
    moving = np.random.default_rng(3).standard_normal(n) * 1e-3
    moving[spin] = 0.0
    for v, rows in ((np.zeros(n), np.arange(n)), (moving, np.delete(np.arange(n), spin))):
        forces, masses = [], []
        for system in systems:
            system.data.speed_profile[1][:] = 0.0
            force, mass = np.zeros(n), np.zeros((n, n))
            # The grid is read at the patch of the previous evaluation (flexible.py keeps
            # it), a fixed-point iteration that the settling of each model left at a
            # slightly different point: two evaluations differ by 3e-4 N, six by none.
            for _ in range(6):
                evaluate_system(system.data, 0.0, q, v, PART_ALL, force, mass)
            forces.append(force)
            masses.append(mass)
        scale = np.abs(forces[0]).max()
        np.testing.assert_allclose(forces[1][rows], forces[0][rows], rtol=0, atol=1e-9 * scale)
        keep = np.delete(np.arange(n), spin)
        np.testing.assert_allclose(masses[1][np.ix_(keep, keep)], masses[0][np.ix_(keep, keep)],
                                   rtol=0, atol=1e-9 * np.abs(masses[0]).max())
