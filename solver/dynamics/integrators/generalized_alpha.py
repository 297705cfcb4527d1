"""Generalized-alpha method of Chung & Hulbert (J. Appl. Mech. 60, 1993) with Newton iterations.

The equations of motion are enforced at the intermediate instants
    M(q_{n+1-af}) a_{n+1-am} = f(t_{n+1-af}, q_{n+1-af}, v_{n+1-af}),   x_{n+1-a} = (1-a) x_{n+1} + a x_n
with the Newmark updates q_{n+1} = q_n + h v_n + h^2 ((1/2 - beta) a_n + beta a_{n+1}) and
v_{n+1} = v_n + h ((1 - gamma) a_n + gamma a_{n+1}), and the parameters from the spectral
radius at infinite frequency rho_inf in [0, 1] (eq. 25 of Chung & Hulbert):
    am = (2 rho_inf - 1)/(rho_inf + 1), af = rho_inf/(rho_inf + 1),
    gamma = 1/2 - am + af, beta = (1 - am + af)^2 / 4   (second order, unconditionally stable).
rho_inf = 1 conserves energy of a linear system (trapezoidal rule); rho_inf = 0 damps the
highest frequencies in one step.

Newton's unknown is a_{n+1}; its iteration matrix (1 - am) M - (1 - af) beta h^2 (K + alpha C)
uses the finite-difference Jacobian of paper eqs. 26-27 with alpha = gamma / (beta h), the
rate at which the velocity moves with the position along a Newton correction. The matrix is
kept (factorised) across steps and rebuilt only when Newton's contraction slows.
"""

import numpy as np
from numba import njit

from solver.dynamics.integrators.base import (STEP_NEWTON_FAILED, STEP_OK, STEP_SINGULAR,
                                               STEP_STOPPED, Integrator, Problem,
                                               commit_problem, evaluate_problem)
from solver.dynamics.integrators.common import (PART_ALL, copy_into, force_jacobian, lu_factor,
                                                lu_solve, solve_acceleration)


def chung_hulbert_parameters(rho_inf: float):
    """(am, af, beta, gamma) of the generalized-alpha method for spectral radius rho_inf in [0, 1]."""
    if not 0.0 <= rho_inf <= 1.0:
        raise ValueError(f"rho_inf must be within [0, 1], got {rho_inf}")
    am = (2.0 * rho_inf - 1.0) / (rho_inf + 1.0)
    af = rho_inf / (rho_inf + 1.0)
    gamma = 0.5 - am + af
    beta = 0.25 * (1.0 - am + af) ** 2
    return am, af, beta, gamma


@njit(cache=True, _nrt=False)
def _newmark(q, v, a, a_new, h, beta, gamma, q_new, v_new):
    """Newmark position and velocity at t + h from the accelerations at t and t + h."""
    for i in range(q.shape[0]):
        q_new[i] = q[i] + h * v[i] + h * h * ((0.5 - beta) * a[i] + beta * a_new[i])
        v_new[i] = v[i] + h * ((1.0 - gamma) * a[i] + gamma * a_new[i])


@njit(cache=True, _nrt=False)
def _blend(x_new, x_old, weight_old, out):
    """out = (1 - weight_old) x_new + weight_old x_old."""
    for i in range(x_new.shape[0]):
        out[i] = (1.0 - weight_old) * x_new[i] + weight_old * x_old[i]


@njit(cache=True, _nrt=False, fastmath={"reassoc", "contract"})
def _residual(force, mass, columns, a_mid, out):
    """out = force - M a_mid over the columns of each row that may be nonzero (``columns``,
    Problem.mass_columns). The sums may be reordered (SIMD lanes): round-off only."""
    for i in range(force.shape[0]):
        s = 0.0
        for j in range(columns[i, 0], columns[i, 1]):
            s += mass[i, j] * a_mid[j]
        out[i] = force[i] - s


@njit(cache=True, _nrt=False)
def _rebuild_matrix(data, t_mid, q_mid, v_mid, coefficients, h, fd_step, block_start,
                    block_size, matrix, pivots, extents, force, f1, work_mass, q_work, v_work):
    """Iteration matrix (1 - am) M - (1 - af) beta h^2 (K + alpha C), factorised in place."""
    am, af, beta, gamma = coefficients[0], coefficients[1], coefficients[2], coefficients[3]
    force_jacobian(data, t_mid, q_mid, v_mid, gamma / (beta * h), fd_step,
                   block_start, block_size, matrix, force, f1, work_mass, q_work, v_work)
    evaluate_problem(data, t_mid, q_mid, v_mid, PART_ALL, force, work_mass)
    c = (1.0 - af) * beta * h * h
    n = q_mid.shape[0]
    for i in range(n):
        for j in range(n):
            matrix[i, j] = (1.0 - am) * work_mass[i, j] - c * matrix[i, j]
    return lu_factor(matrix, pivots, extents)


@njit(cache=True, _nrt=False)
def _newton(data, t, h, q, v, a, coefficients, newton, fd_step, scale, block_start,
            block_size, mass_columns, matrix, pivots, extents, matrix_valid, counters, work,
            work_mass):
    """Newton iterations for a_{n+1} (in work[0]); returns (status, converged, rebuilt)."""
    am, af, beta, gamma = coefficients[0], coefficients[1], coefficients[2], coefficients[3]
    tol, max_iter, slow = newton[0], int(newton[1]), newton[2]
    n = q.shape[0]
    a_new, q_new, v_new, q_mid, v_mid = work[0], work[1], work[2], work[3], work[4]
    force, delta, f1, q_work = work[5], work[6], work[7], work[8]
    t_mid = t + (1.0 - af) * h
    rebuilt = False
    previous = np.inf
    for iteration in range(max_iter):
        _newmark(q, v, a, a_new, h, beta, gamma, q_new, v_new)
        _blend(q_new, q, af, q_mid)
        _blend(v_new, v, af, v_mid)
        if not matrix_valid[0]:
            if not _rebuild_matrix(data, t_mid, q_mid, v_mid, coefficients, h,
                                   fd_step, block_start, block_size, matrix, pivots, extents,
                                   force, f1, work_mass, q_work, delta):
                return STEP_SINGULAR, False, rebuilt
            matrix_valid[0] = True
            rebuilt = True
            counters[2] += 1
        evaluate_problem(data, t_mid, q_mid, v_mid, PART_ALL, force, work_mass)
        # correction from the residual f - M a_{n+1-am} and the kept iteration matrix
        a_mid = f1  # scratch until the next rebuild
        for j in range(n):
            a_mid[j] = (1.0 - am) * a_new[j] + am * a[j]
        _residual(force, work_mass, mass_columns, a_mid, delta)
        lu_solve(matrix, pivots, extents, delta)
        size = 0.0
        for i in range(n):
            a_new[i] += delta[i]
            size = max(size, abs(delta[i]) * beta * h * h / scale[i])
        counters[1] += 1
        if size <= tol:
            return STEP_OK, True, rebuilt
        if iteration > 0 and size > slow * previous:
            matrix_valid[0] = False  # contraction slowed: rebuild at the next iterate
        previous = size
    return STEP_OK, False, rebuilt


@njit(cache=True, _nrt=False)
def generalized_alpha_advance(data, n_steps, t, h, q, v, a, coefficients,
                              newton, fd_step, scale, block_start, block_size, mass_columns,
                              matrix, pivots, extents, matrix_valid, counters, work, work_mass):
    """Take up to n_steps steps in place; returns (status, steps taken, new time).

    coefficients: [am, af, beta, gamma]; newton: [tolerance, max iterations, slow ratio,
    accept] (the matrix is rebuilt when a correction shrinks by less than ``slow ratio``;
    with accept = 1 a step that does not converge is taken with its last iterate);
    matrix/pivots/extents: the factorised iteration matrix kept between calls, valid when
    ``matrix_valid[0]``; mass_columns int64[n, 2] (Problem.mass_columns); counters int64[4]: steps, Newton iterations, Jacobian updates,
    steps accepted without convergence;
    work float64[10, n]: scratch, but row 9, the acceleration of the step before (kept
    between calls for the predictor); work_mass float64[n, n]: scratch.
    """
    beta, gamma = coefficients[2], coefficients[3]
    a_new, q_new, v_new, a_previous = work[0], work[1], work[2], work[9]
    for step in range(n_steps):
        # predictor: the acceleration extrapolated linearly from the last two steps (a
        # constant one costs the flexible wheelset's 75-340 Hz modes an extra iteration)
        for i in range(a.shape[0]):
            a_new[i] = 2.0 * a[i] - a_previous[i]
        status, converged, rebuilt = _newton(data, t, h, q, v, a, coefficients,
                                             newton, fd_step, scale, block_start, block_size,
                                             mass_columns, matrix, pivots, extents,
                                             matrix_valid, counters, work, work_mass)
        if status == STEP_OK and not converged and not rebuilt:
            # the kept matrix was too old for this step: retry it once with a fresh one
            matrix_valid[0] = False
            copy_into(a, a_new)
            status, converged, rebuilt = _newton(data, t, h, q, v, a, coefficients,
                                                 newton, fd_step, scale, block_start,
                                                 block_size, mass_columns, matrix, pivots,
                                                 extents, matrix_valid, counters, work,
                                                 work_mass)
        if status != STEP_OK:
            return status, step, t
        if not converged:
            if newton[3] == 0.0:
                return STEP_NEWTON_FAILED, step, t
            counters[3] += 1  # accepted as it is (see GeneralizedAlpha.advance)
        _newmark(q, v, a, a_new, h, beta, gamma, q_new, v_new)
        copy_into(q_new, q)
        copy_into(v_new, v)
        copy_into(a, a_previous)
        copy_into(a_new, a)
        t += h
        counters[0] += 1
        if commit_problem(data, t, q, v):
            return STEP_STOPPED, step + 1, t
    return STEP_OK, n_steps, t


class GeneralizedAlpha(Integrator):
    """Generalized-alpha (Chung-Hulbert) with Newton iterations and a kept FD Jacobian.

    rho_inf: spectral radius at infinite frequency, [0, 1]; newton_tol: relative to the
    problem's coordinate scales; max_iterations per Newton solve; slow_ratio: rebuild the
    iteration matrix when a correction is larger than this fraction of the previous one;
    accept_unconverged: take a step that still fails at dt / 2^MAX_HALVINGS with its last
    iterate instead of stopping (a force that jumps, e.g. a contact patch that appears with
    a finite load, has no converged solution at any step); such steps are counted and their
    times kept in ``unconverged_times`` so that the run can report them.
    """

    name = "generalized-alpha"
    #: A failing step is halved at most this many times (dt / 8).
    MAX_HALVINGS = 3

    def __init__(self, problem: Problem, t0, q0, v0, dt, rho_inf=0.8, newton_tol=1e-6,
                 max_iterations=8, slow_ratio=0.3, accept_unconverged=False):
        super().__init__(problem, t0, q0, v0, dt)
        self.coefficients = np.array(chung_hulbert_parameters(rho_inf))
        self.newton = np.array([newton_tol, max_iterations, slow_ratio, 0.0])
        n = problem.n
        self.matrix = np.zeros((n, n))
        self.pivots = np.zeros(n, dtype=np.int64)
        self.extents = np.zeros((2, n), dtype=np.int64)
        self.matrix_valid = np.zeros(1, dtype=np.bool_)
        self.counters = np.zeros(4, dtype=np.int64)
        self.work = np.zeros((10, n))
        self.work_mass = np.zeros((n, n))
        self.mass_columns = problem.mass_columns()
        self.halvings = 0
        self.accept_unconverged = accept_unconverged
        self.unconverged_times = []
        # consistent initial acceleration a_0 = M^-1 f(t0, q0, v0)
        if not solve_acceleration(problem.data, self.t, self.q, self.v,
                                  self.a, self.work[5], self.work_mass, self.pivots,
                                  self.extents):
            raise ValueError("singular mass matrix at the initial state")
        self.work[9] = self.a  # the first predictor is the initial acceleration

    def _advance(self, n_steps, h):
        p = self.problem
        status, taken, self.t = generalized_alpha_advance(
            p.data, n_steps, self.t, h, self.q, self.v, self.a,
            self.coefficients, self.newton, p.fd_step, p.scale, p.block_start, p.block_size,
            self.mass_columns, self.matrix, self.pivots, self.extents, self.matrix_valid,
            self.counters, self.work, self.work_mass)
        return status, taken

    def _halved(self, h, depth):
        """Take the step h as two halves, recursively; at the deepest level a half step that
        still does not converge is accepted with its last iterate (and its time recorded in
        ``unconverged_times``) when ``accept_unconverged``, else the step fails."""
        self.halvings += 1
        deepest = depth == self.MAX_HALVINGS
        for _ in range(2):
            self.matrix_valid[0] = False  # the iteration matrix depends on the step
            self.work[9] = self.a  # and so does the extrapolating predictor: hold a
            before = self.counters[3]
            self.newton[3] = 1.0 if (deepest and self.accept_unconverged) else 0.0
            status, _ = self._advance(1, h / 2)
            self.newton[3] = 0.0
            if self.counters[3] > before:
                self.unconverged_times.append(self.t)
            if status == STEP_NEWTON_FAILED and not deepest:
                status = self._halved(h / 2, depth + 1)
            if status != STEP_OK:
                return status
        self.matrix_valid[0] = False
        return STEP_OK

    def advance(self, n_steps: int):
        """Take n_steps steps of dt. A step whose Newton iterations fail even with a fresh
        Jacobian is retried as two half steps (down to dt / 2^MAX_HALVINGS), so that a
        sudden change of contact (a flange coming in) does not end the run; the outputs stay
        on the grid of dt. Returns (status, steps of dt taken)."""
        taken = 0
        status = STEP_OK
        while taken < n_steps:
            status, k = self._advance(n_steps - taken, self.dt)
            taken += k
            if status == STEP_NEWTON_FAILED:
                status = self._halved(self.dt, 1)
                if status == STEP_OK or status == STEP_STOPPED:
                    taken += 1
            if status != STEP_OK:
                break
        self.stats.steps, self.stats.newton_iterations, self.stats.jacobian_updates = (
            int(c) for c in self.counters[:3])
        return status, taken
