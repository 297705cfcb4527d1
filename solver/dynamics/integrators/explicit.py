"""Classical fourth-order Runge-Kutta on the first-order form (q' = v, v' = M^-1 f).

The explicit reference for cross-checking the implicit method: no Jacobian, no Newton, but
the step must resolve the stiffest mode (the wheel on the Hertz spring) and, at low speed,
the creep damping (whose rate grows like 1/V).
"""

import numpy as np
from numba import njit

from solver.dynamics.integrators.base import (STEP_OK, STEP_SINGULAR, STEP_STOPPED, Integrator,
                                               Problem, commit_problem)
from solver.dynamics.integrators.common import solve_acceleration


@njit(cache=True)
def runge_kutta_advance(data, n_steps, t, h, q, v, a, counters, work,
                        work_mass, pivots, extents):
    """Take up to n_steps RK4 steps in place; returns (status, steps taken, new time).

    work float64[11, n], work_mass float64[n, n], pivots int64[n], extents int64[2, n]:
    scratch;
    counters int64[3]: steps (the other two stay zero: no Newton, no Jacobian).
    """
    n = q.shape[0]
    qs, vs, force = work[0], work[1], work[2]
    k1v, k2v, k3v, k4v = work[3], work[4], work[5], work[6]
    k1a, k2a, k3a, k4a = work[7], work[8], work[9], work[10]
    for step in range(n_steps):
        k1v[:] = v
        if not solve_acceleration(data, t, q, v, k1a, force, work_mass, pivots, extents):
            return STEP_SINGULAR, step, t
        for i in range(n):
            qs[i] = q[i] + 0.5 * h * k1v[i]
            vs[i] = v[i] + 0.5 * h * k1a[i]
        k2v[:] = vs
        if not solve_acceleration(data, t + 0.5 * h, qs, vs, k2a, force, work_mass,
                                  pivots, extents):
            return STEP_SINGULAR, step, t
        for i in range(n):
            qs[i] = q[i] + 0.5 * h * k2v[i]
            vs[i] = v[i] + 0.5 * h * k2a[i]
        k3v[:] = vs
        if not solve_acceleration(data, t + 0.5 * h, qs, vs, k3a, force, work_mass,
                                  pivots, extents):
            return STEP_SINGULAR, step, t
        for i in range(n):
            qs[i] = q[i] + h * k3v[i]
            vs[i] = v[i] + h * k3a[i]
        k4v[:] = vs
        if not solve_acceleration(data, t + h, qs, vs, k4a, force, work_mass, pivots, extents):
            return STEP_SINGULAR, step, t
        for i in range(n):
            q[i] += h / 6.0 * (k1v[i] + 2.0 * k2v[i] + 2.0 * k3v[i] + k4v[i])
            v[i] += h / 6.0 * (k1a[i] + 2.0 * k2a[i] + 2.0 * k3a[i] + k4a[i])
        t += h
        counters[0] += 1
        a[:] = k4a
        if commit_problem(data, t, q, v):
            return STEP_STOPPED, step + 1, t
    return STEP_OK, n_steps, t


class RungeKutta4(Integrator):
    """Explicit classical Runge-Kutta of order 4, fixed step."""

    name = "rk4"

    def __init__(self, problem: Problem, t0, q0, v0, dt):
        super().__init__(problem, t0, q0, v0, dt)
        n = problem.n
        self.counters = np.zeros(3, dtype=np.int64)
        self.work = np.zeros((11, n))
        self.work_mass = np.zeros((n, n))
        self.pivots = np.zeros(n, dtype=np.int64)
        self.extents = np.zeros((2, n), dtype=np.int64)

    def advance(self, n_steps: int):
        p = self.problem
        status, taken, self.t = runge_kutta_advance(
            p.data, n_steps, self.t, self.dt, self.q, self.v, self.a,
            self.counters, self.work, self.work_mass, self.pivots, self.extents)
        self.stats.steps = int(self.counters[0])
        return status, taken
