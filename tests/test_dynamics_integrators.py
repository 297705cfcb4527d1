"""The integrators on systems with known solutions (no contact, no vehicle).

References nobody here wrote: the damped oscillator's closed form, the large-amplitude pendulum
period 4 K(sin(theta0/2)) / omega0 (complete elliptic integral), and the spectral radius of
generalized-alpha at infinite frequency, which Chung & Hulbert (1993) prove to be rho_inf.
"""

import numpy as np
import pytest
from scipy.special import ellipk

from solver.dynamics.integrators import METHODS, STEP_OK, GeneralizedAlpha, RungeKutta4
from solver.dynamics.integrators.examples import oscillator_problem, pendulum_problem


def _damped_exact(t, omega, zeta, q0):
    wd = omega * np.sqrt(1 - zeta**2)
    return q0 * np.exp(-zeta * omega * t) * (np.cos(wd * t) + zeta * omega / wd * np.sin(wd * t))


def _run(cls, problem, q0, v0, dt, t_end, **kw):
    solver = cls(problem, 0.0, [q0], [v0], dt, **kw)
    status, taken = solver.advance(int(round(t_end / dt)))
    assert status == STEP_OK
    return solver


@pytest.mark.parametrize("cls, order", [(GeneralizedAlpha, 2), (RungeKutta4, 4)])
def test_damped_oscillator_converges_at_the_method_order(cls, order):
    # omega = 2 pi 2 Hz, zeta = 5 %: halving the step divides the error by 2^order in the
    # asymptotic range (h <= T / 100, where RK4's ratio is already 13.4 of 16): within 20 %.
    m, omega, zeta = 2.0, 2 * np.pi * 2.0, 0.05
    problem = oscillator_problem(m, 2 * zeta * omega * m, omega**2 * m)
    exact = _damped_exact(1.0, omega, zeta, 1e-3)
    errors = [abs(_run(cls, problem, 1e-3, 0.0, dt, 1.0).q[0] - exact) for dt in (0.005, 0.0025)]
    assert errors[0] / errors[1] == pytest.approx(2**order, rel=0.2)
    assert errors[1] < 1e-4 * 1e-3  # and small: 1e-4 of the amplitude


@pytest.mark.parametrize("rho_inf", [0.0, 0.5, 0.8, 1.0])
def test_generalized_alpha_spectral_radius_at_high_frequency_is_rho_inf(rho_inf):
    # The one-step amplification matrix of (q, h v, h^2 a) for an undamped oscillator with
    # omega h = 1e6 (the infinite-frequency limit) has spectral radius rho_inf (Chung &
    # Hulbert 1993, eq. 25); built column by column from one step of each unit state.
    # Tolerance 1e-3: the finite omega h moves a triple root at 0 (rho_inf = 0) by
    # O((omega h)^(-2/3)) = 1e-4, a simple root by less.
    dt, omega = 1e-3, 1e9
    problem = oscillator_problem(1.0, 0.0, omega**2)
    solver = GeneralizedAlpha(problem, 0.0, [0.0], [0.0], dt, rho_inf=rho_inf, newton_tol=1e-13)
    amplification = np.zeros((3, 3))
    for column in range(3):
        unit = np.eye(3)[column]
        solver.q[:], solver.v[:], solver.a[:] = unit[0], unit[1] / dt, unit[2] / dt**2
        assert solver.advance(1)[0] == STEP_OK
        amplification[:, column] = solver.q[0], solver.v[0] * dt, solver.a[0] * dt**2
    assert max(abs(np.linalg.eigvals(amplification))) == pytest.approx(rho_inf, abs=1e-3)


def test_generalized_alpha_conserves_energy_at_rho_inf_one():
    # rho_inf = 1 is the trapezoidal rule: energy of an undamped linear oscillator is exact
    # up to round-off (1e-10 relative over 1000 steps).
    problem = oscillator_problem(1.0, 0.0, (2 * np.pi) ** 2)
    solver = _run(GeneralizedAlpha, problem, 1.0, 0.0, 0.01, 10.0, rho_inf=1.0)
    energy = 0.5 * solver.v[0] ** 2 + 0.5 * (2 * np.pi) ** 2 * solver.q[0] ** 2
    assert energy == pytest.approx(0.5 * (2 * np.pi) ** 2, rel=1e-10)


@pytest.mark.parametrize("method", sorted(METHODS))
def test_large_amplitude_pendulum_period(method):
    # theta0 = 2 rad: T = 4 K(k^2 = sin^2(1)) / omega0. With 2000 steps per period the
    # period error of a second-order method is ~ (omega h)^2 / 12 < 1e-5: tolerance 1e-4.
    m, length, g, theta0 = 1.5, 0.8, 9.81, 2.0
    omega0 = np.sqrt(g / length)
    period = 4 * ellipk(np.sin(theta0 / 2) ** 2) / omega0
    problem = pendulum_problem(m, length, g)
    dt = period / 2000
    solver = METHODS[method](problem, 0.0, [theta0], [0.0], dt)
    times, angles = [0.0], [theta0]
    for _ in range(2100):
        solver.advance(1)
        times.append(solver.t)
        angles.append(solver.q[0])
    angles = np.array(angles)
    i = np.nonzero((angles[:-1] > 0) & (angles[1:] <= 0))[0][0]  # first downward zero: T / 4
    t_zero = times[i] + (times[i + 1] - times[i]) * angles[i] / (angles[i] - angles[i + 1])
    assert 4 * t_zero == pytest.approx(period, rel=1e-4)
    if method == "generalized-alpha":
        # the Jacobian is kept while Newton converges: far fewer updates than steps
        assert solver.stats.jacobian_updates < solver.stats.steps / 10


def test_lu_solves_a_block_sparse_matrix_like_numpy():
    """The dense LU (common.lu_factor, which skips zero multipliers, and lu_solve) against
    LAPACK (numpy.linalg.solve) on a vehicle-like matrix: diagonal blocks of 6
    coupled only through a few off-block entries, most entries exactly zero, and a pivot
    that needs a row exchange. Tolerance 1e-12 relative: the condition number is about 1e3,
    round-off 1e-16. The factors, kept transposed, are LAPACK's (scipy.linalg.lu_factor,
    the same partial pivoting) to the same tolerance."""
    import scipy.linalg

    from solver.dynamics.integrators.common import lu_factor, lu_solve

    rng = np.random.default_rng(5)
    n, size = 24, 6
    a = np.zeros((n, n))
    for start in range(0, n, size):
        a[start:start + size, start:start + size] = rng.normal(size=(size, size)) + 8 * np.eye(size)
    a[2, 14], a[14, 2], a[20, 7] = 1.5, -0.7, 2.0  # couplings between blocks
    a[[0, 1]] = a[[1, 0]]  # a small pivot on the diagonal: partial pivoting exchanges rows
    b = rng.normal(size=n)
    lu, pivots, x = a.copy(), np.zeros(n, dtype=np.int64), b.copy()
    extents = np.zeros((2, n), dtype=np.int64)
    assert lu_factor(lu, pivots, extents)
    assert np.count_nonzero(lu) < n * n / 2  # the factors keep most zeros
    lapack, lapack_pivots = scipy.linalg.lu_factor(a)
    assert np.array_equal(pivots, lapack_pivots)
    np.testing.assert_allclose(lu.T, lapack, rtol=1e-12, atol=1e-14)
    # the extents bound the nonzeros of each column of L (below the diagonal) and of U (above
    # it) of LAPACK's factors, and the solve that skips beyond them is LAPACK's solve
    lower, upper = np.tril(lapack, -1), np.triu(lapack, 1)
    for j in range(n):
        rows_l, rows_u = np.flatnonzero(lower[:, j]), np.flatnonzero(upper[:, j])
        assert extents[0, j] == (rows_l.max() + 1 if rows_l.size else j + 1)
        assert extents[1, j] == (rows_u.min() if rows_u.size else j)
    # the couplings fill in L, yet the solve visits barely half of its triangle
    assert (extents[0] - np.arange(n) - 1).sum() < 0.55 * n * (n - 1) / 2
    lu_solve(lu, pivots, extents, x)
    assert x == pytest.approx(np.linalg.solve(a, b), rel=1e-12, abs=1e-14)
