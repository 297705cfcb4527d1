"""FFRF mass matrix and quadratic velocity vector against the mechanics of a point cloud.

The reference is the point cloud of tests/rotor_bodies.py moved by r_p = R + A (u_p + Phi_p q):
its kinetic energy, momentum and angular momentum are summed point by point, without the
invariants, the G_bar matrix or any formula of solver/flexible/ffrf.py.
"""

from types import SimpleNamespace

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from rotor_bodies import invariants_of_cloud, point_cloud, two_disc_rotor
from flexwheelset.errors import InputError
from solver.flexible.campbell import held_spin_modal_matrix, held_spin_modal_rates
from solver.flexible.ffrf import (angular_velocity_matrix, ffrf_inertia, jacobi_integral,
                                  modal_elastic_force, prepare_ffrf, rotation_matrix)


def euler_rotation(angles):
    """A = Rz(psi) Rx(phi) Ry(theta) from plain numpy (angles = phi, theta, psi)."""
    phi, theta, psi = angles
    rz = np.array([[np.cos(psi), -np.sin(psi), 0], [np.sin(psi), np.cos(psi), 0], [0, 0, 1]])
    rx = np.array([[1, 0, 0], [0, np.cos(phi), -np.sin(phi)], [0, np.sin(phi), np.cos(phi)]])
    ry = np.array([[np.cos(theta), 0, np.sin(theta)], [0, 1, 0], [-np.sin(theta), 0, np.cos(theta)]])
    return rz @ rx @ ry


def cloud_state(cloud, x, xdot):
    """Positions and velocities (P, 3) of the cloud points; A_dot by central differences."""
    positions, masses, fields = cloud
    n = fields.shape[2]
    A = euler_rotation(x[3:6])
    h = 1e-6
    A_dot = sum((euler_rotation(x[3:6] + h * e) - euler_rotation(x[3:6] - h * e)) / (2 * h) * rate
                for e, rate in zip(np.eye(3), xdot[3:6]))
    u_bar = positions + fields @ x[6:6 + n]
    r = x[:3] + u_bar @ A.T
    v = xdot[:3] + u_bar @ A_dot.T + (fields @ xdot[6:6 + n]) @ A.T
    return r, v


@pytest.fixture(scope="module")
def skewed_cloud():
    """Two-disc rotor cloud with the frame origin off the mass centre and fields that are not
    mean-axis modes (a constant translation and a rotation added), so every invariant is nonzero."""
    model, _ = two_disc_rotor(n_modes=5)
    positions, masses, fields = point_cloud(model)
    positions = positions + np.array([0.03, -0.05, 0.02])
    rng = np.random.default_rng(3)
    fields = fields + 0.01 * rng.standard_normal((1, 3, fields.shape[2]))
    fields = fields + np.cross(0.02 * rng.standard_normal(3), positions)[:, :, None]
    return positions, masses, fields


def body_of(cloud, stiffness):
    """The minimal FlexibleBody view prepare_ffrf needs."""
    n = cloud[2].shape[2]
    return SimpleNamespace(invariants=invariants_of_cloud(*cloud), n_modes=n, frequencies_hz=np.sqrt(stiffness) / (2 * np.pi),
                           modal_damping=np.zeros(n), modal_stiffness=stiffness)


def test_angular_velocity_matrix_matches_A_transpose_A_dot():
    """omega~ = A^T A_dot (finite differences, h = 1e-6: error ~1e-10) for G_bar of paper eq. 10."""
    angles, rates = np.array([0.2, 1.1, -0.4]), np.array([0.3, 50.0, -0.7])
    h = 1e-6
    A = euler_rotation(angles)
    A_dot = sum((euler_rotation(angles + h * e) - euler_rotation(angles - h * e)) / (2 * h) * r for e, r in zip(np.eye(3), rates))
    skew = A.T @ A_dot
    g = np.zeros((3, 3))
    angular_velocity_matrix(angles[0], angles[1], g)
    omega = g @ rates
    np.testing.assert_allclose([skew[2, 1], skew[0, 2], skew[1, 0]], omega, atol=1e-7)
    a = np.zeros((3, 3))
    rotation_matrix(*angles, a)
    np.testing.assert_allclose(a, A, atol=1e-15)


def test_kinetic_energy_equals_point_cloud(skewed_cloud):
    """1/2 x_dot^T M x_dot equals the summed 1/2 m |v|^2 of the cloud; relative 1e-9 (the
    finite-difference A_dot of the reference is accurate to ~1e-10)."""
    n = skewed_cloud[2].shape[2]
    body = prepare_ffrf(body_of(skewed_cloud, np.ones(n)))
    rng = np.random.default_rng(1)
    a, g, M = np.zeros((3, 3)), np.zeros((3, 3)), np.zeros((6 + n, 6 + n))
    for _ in range(5):
        x = np.concatenate([rng.standard_normal(6), 0.05 * rng.standard_normal(n)])
        xdot = np.concatenate([rng.standard_normal(3), [0.5, 80.0, -0.3], rng.standard_normal(n)])
        ffrf_inertia(body, x, xdot, a, g, M, np.zeros(6 + n), True)
        _, v = cloud_state(skewed_cloud, x, xdot)
        reference = 0.5 * np.sum(skewed_cloud[1] * np.sum(v * v, axis=1))
        assert 0.5 * xdot @ M @ xdot == pytest.approx(reference, rel=1e-9)


def cloud_positions(cloud, x):
    """Positions (P, 3) of the cloud points for the coordinates x = [R, phi, theta, psi, q]."""
    positions, _, fields = cloud
    return x[:3] + (positions + fields @ x[6:]) @ euler_rotation(x[3:6]).T


def test_equations_of_motion_equal_point_cloud_inertia_forces(skewed_cloud):
    """M x_ddot - Q_v equals the generalized inertia force sum_p m_p (dr_p/dx)^T r_ddot_p of the
    cloud (Lagrange's equations), with dr_p/dx and r_ddot_p by finite differences of the
    positions alone. This checks every term, also the skew (Coriolis) ones that do no work and
    so escape energy and momentum checks; tolerance 1e-6 of the force scale (second differences
    with h = 2e-5 are accurate to
    ~(h omega)^2 / 12 = 2e-7 at the 80 rad/s spin)."""
    n = skewed_cloud[2].shape[2]
    body = prepare_ffrf(body_of(skewed_cloud, np.ones(n)))
    rng = np.random.default_rng(11)
    a, g, M, Q = np.zeros((3, 3)), np.zeros((3, 3)), np.zeros((6 + n, 6 + n)), np.zeros(6 + n)
    masses = skewed_cloud[1][:, None]
    for _ in range(3):
        x = np.concatenate([rng.standard_normal(6), 0.05 * rng.standard_normal(n)])
        xdot = np.concatenate([rng.standard_normal(3), [0.5, 80.0, -0.3], rng.standard_normal(n)])
        xddot = rng.standard_normal(6 + n)
        h = 2e-5
        r_ddot = (cloud_positions(skewed_cloud, x + h * xdot + 0.5 * h * h * xddot) - 2 * cloud_positions(skewed_cloud, x)
                  + cloud_positions(skewed_cloud, x - h * xdot + 0.5 * h * h * xddot)) / h**2
        reference = np.empty(6 + n)
        for j in range(6 + n):
            e = np.zeros(6 + n)
            e[j] = 1e-6
            jacobian = (cloud_positions(skewed_cloud, x + e) - cloud_positions(skewed_cloud, x - e)) / 2e-6
            reference[j] = np.sum(masses * jacobian * r_ddot)
        ffrf_inertia(body, x, xdot, a, g, M, Q, True)
        np.testing.assert_allclose(M @ xddot - Q, reference, atol=1e-6 * np.abs(reference).max())


def test_free_body_conserves_energy_momentum_and_angular_momentum(skewed_cloud):
    """Free flight of the flexible body: M x_ddot = Q_v - K q from random velocities (spin 60
    rad/s, tumbling, modal velocities) for 0.05 s with DOP853 at rtol 1e-11. The point-cloud
    energy, linear and angular momentum stay constant to 1e-7 relative: any missing or wrong
    quadratic-velocity term (Coriolis, centrifugal, gyroscopic, transport) breaks one of them by
    orders of magnitude more, the integrator error is ~1e-9."""
    n = skewed_cloud[2].shape[2]
    stiffness = (2 * np.pi * np.array([60.0, 90.0, 95.0, 170.0, 180.0])) ** 2
    body = prepare_ffrf(body_of(skewed_cloud, stiffness))
    a, g = np.zeros((3, 3)), np.zeros((3, 3))
    M, Q, F = np.zeros((6 + n, 6 + n)), np.zeros(6 + n), np.zeros(n)

    def rhs(t, state):
        x, xdot = state[:6 + n], state[6 + n:]
        ffrf_inertia(body, x, xdot, a, g, M, Q, True)
        modal_elastic_force(body, x[6:], xdot[6:], xdot[4], F)
        Q[6:] += F
        return np.concatenate([xdot, np.linalg.solve(M, Q)])

    def invariants(state):
        x, xdot = state[:6 + n], state[6 + n:]
        r, v = cloud_state(skewed_cloud, x, xdot)
        m = skewed_cloud[1][:, None]
        energy = 0.5 * np.sum(m * v * v) + 0.5 * np.sum(stiffness * x[6:] ** 2)
        return energy, np.sum(m * v, axis=0), np.sum(m * np.cross(r, v), axis=0)

    rng = np.random.default_rng(7)
    x0 = np.concatenate([[0.1, -0.2, 0.3, 0.05, 0.4, -0.1], 1e-3 * rng.standard_normal(n)])
    xdot0 = np.concatenate([[1.0, -0.5, 0.2, 2.0, 60.0, -1.5], 0.3 * rng.standard_normal(n)])
    start = np.concatenate([x0, xdot0])
    solution = solve_ivp(rhs, (0.0, 0.05), start, method="DOP853", rtol=1e-11, atol=1e-13)
    assert solution.success
    e0, p0, h0 = invariants(start)
    e1, p1, h1 = invariants(solution.y[:, -1])
    assert e1 == pytest.approx(e0, rel=1e-7)
    np.testing.assert_allclose(p1, p0, atol=1e-7 * np.linalg.norm(p0))
    np.testing.assert_allclose(h1, h0, atol=1e-7 * np.linalg.norm(h0))


def test_jacobi_integral_conserved_with_spin_held():
    """Spin held at 200 rad/s (frame at rest otherwise), no damping, no forces, modal velocities
    at the start: implicit midpoint over 2 s keeps the Jacobi integral (modal kinetic + strain -
    frame kinetic energy of the deformed body, which holds the spin softening) within 1e-4
    relative. Midpoint conserves quadratic invariants of a linear system exactly, so
    the measured drift is round-off and Newton tolerance; a Coriolis matrix that is not skew or a
    softening term inconsistent with the inertia invariants would drift at O(1)."""
    _, flexible = two_disc_rotor(n_modes=5)
    body = prepare_ffrf(flexible)
    n = 5
    omega = np.array([0.0, 200.0, 0.0])
    q, qdot = np.zeros(n), np.full(n, 0.2)
    h0 = jacobi_integral(body, omega, q, qdot)
    dt, steps = 2e-4, 10000
    state = np.concatenate([q, qdot])
    rates = np.zeros(2 * n)
    system = held_spin_modal_matrix(body, omega)
    lhs = np.eye(2 * n) - 0.5 * dt * system
    worst = 0.0
    for _ in range(steps):
        guess = state.copy()
        for _newton in range(3):
            mid = 0.5 * (state + guess)
            held_spin_modal_rates(body, omega, mid, rates)
            residual = guess - state - dt * rates
            guess -= np.linalg.solve(lhs, residual)
        state = guess
        worst = max(worst, abs(jacobi_integral(body, omega, state[:n], state[n:]) - h0) / abs(h0))
    assert worst < 1e-4


def test_prepare_rejects_more_modes_than_the_file():
    _, flexible = two_disc_rotor(n_modes=5)
    with pytest.raises(InputError, match="6 modes asked, the body file holds 5"):
        prepare_ffrf(flexible, n_modes=6)
