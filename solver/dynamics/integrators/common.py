"""Numerics shared by the integrators: dense LU, the finite-difference force Jacobian.

Everything here is compiled (numba) and works in place on arrays allocated once by the
caller, so that a time step allocates nothing (docs/contracts.md).
"""

import numpy as np
from numba import njit

from solver.dynamics.integrators.base import evaluate_problem

#: ``part`` argument of a problem's ``evaluate``: every force (and the mass matrix).
PART_ALL = -2
#: ``part``: every force except the block-local ones (contact), i.e. the coupling forces.
PART_COUPLING = -1
# part >= 0: only the block-local forces of block ``part`` (a wheelset's contact forces).


@njit(cache=True, inline="always")
def copy_into(source, target):
    """target[...] = source, element by element, for C-contiguous arrays of the same size.

    numba's slice assignment may copy through a temporary (when it cannot rule out overlap),
    an allocation that the per-step functions, compiled without numba's runtime, must not make.
    """
    flat_source, flat_target = source.reshape(source.size), target.reshape(target.size)
    for i in range(flat_source.size):
        flat_target[i] = flat_source[i]


@njit(cache=True, _nrt=False)
def lu_factor(a, pivots, extents):
    """LU factorisation with partial pivoting, in place (Golub & Van Loan, alg. 3.4.1).

    a: float64[n, n], overwritten by the factors TRANSPOSED: a[j, i] = L[i, j] below the
    diagonal of L (unit lower) and a[j, i] = U[i, j] on and above the diagonal of U, so that
    `lu_solve` runs along rows (contiguous, in SIMD lanes) where it works down columns.
    pivots: int64[n], row exchanged with row k at step k.
    extents: int64[2, n], set here: extents[0, j] is one past the last nonzero of column j
    of L, extents[1, j] the first nonzero of column j of U above the diagonal. The
    matrices of a vehicle couple each body to a few others, so about half of each factor
    stays exactly zero beyond these extents, and `lu_solve` skips it.
    Returns False when a pivot is exactly zero (singular matrix).
    """
    n = a.shape[0]
    for k in range(n):
        p = k
        big = abs(a[k, k])
        for i in range(k + 1, n):
            if abs(a[i, k]) > big:
                big = abs(a[i, k])
                p = i
        pivots[k] = p
        if big == 0.0:
            return False
        if p != k:
            for j in range(n):
                tmp = a[k, j]
                a[k, j] = a[p, j]
                a[p, j] = tmp
        inv = 1.0 / a[k, k]
        for i in range(k + 1, n):
            a[i, k] *= inv
            lik = a[i, k]
            if lik != 0.0:
                for j in range(k + 1, n):
                    a[i, j] -= lik * a[k, j]
    for i in range(n):
        for j in range(i + 1, n):
            tmp = a[i, j]
            a[i, j] = a[j, i]
            a[j, i] = tmp
    for j in range(n):
        end = j + 1
        for i in range(n - 1, j, -1):
            if a[j, i] != 0.0:
                end = i + 1
                break
        start = j
        for i in range(j):
            if a[j, i] != 0.0:
                start = i
                break
        extents[0, j] = end
        extents[1, j] = start
    return True


@njit(cache=True, _nrt=False)
def lu_solve(lu, pivots, extents, b):
    """Solve A x = b in place (b becomes x) with the (transposed) factors and the extents of
    their columns from `lu_factor`.

    Column-oriented substitutions: each solved unknown is taken out of all the rows still to
    be solved at once, a loop over a contiguous row of ``lu`` that runs in SIMD lanes; the
    exact zeros beyond a column's extent are not visited (each b[i] gets the same
    operations in the same order, the zero terms left out).
    """
    n = lu.shape[0]
    for k in range(n):
        p = pivots[k]
        if p != k:
            tmp = b[k]
            b[k] = b[p]
            b[p] = tmp
    for j in range(n):  # L y = b, column j of L is row j of lu beyond the diagonal
        x = b[j]
        for i in range(j + 1, extents[0, j]):
            b[i] -= lu[j, i] * x
    for j in range(n - 1, -1, -1):  # U x = y, column j of U is row j of lu up to the diagonal
        b[j] /= lu[j, j]
        x = b[j]
        for i in range(extents[1, j], j):
            b[i] -= lu[j, i] * x


@njit(cache=True)
def _increment(x, step):
    """Finite-difference increment for a coordinate of value x: at least ``step``, at least
    1e-8 |x| (so that it is not lost in the round-off of x), and exactly representable as a
    difference (x + d) - x."""
    d = max(step, 1e-8 * abs(x))
    return (x + d) - x


@njit(cache=True, _nrt=False)
def force_jacobian(data, t, q, v, alpha, fd_step, block_start, block_size,
                   jac, f0, f1, mass_scratch, q_work, v_work):
    """Finite-difference Jacobian of the generalized forces, paper eqs. 26-27.

    Column j is [f(q + d e_j, v + alpha d e_j) - f(q, v)] / d: position and velocity are
    perturbed together with the integrator's alpha = d v / d q (for generalized-alpha
    gamma / (beta h)), so one force evaluation per coordinate gives K + alpha C. The forces
    are split as the problem's `evaluate` allows: the coupling forces (suspension, gravity,
    inertia) are differentiated over all coordinates; each block's local forces (a
    wheelset's contact, which depends only on that wheelset's coordinates, paper section 3.3)
    only over the block's own coordinates, so the contact search runs 6 + n times per
    wheelset, not once per coordinate of the vehicle.

    data: the problem's data (its functions are found by `base.register_problem`).
    t: s; q, v: coordinates and velocities; alpha: 1/s; fd_step: perturbation per coordinate.
    jac: float64[n, n] out; f0, f1, mass_scratch, q_work, v_work: scratch arrays.
    """
    n = q.shape[0]
    copy_into(q, q_work)
    copy_into(v, v_work)
    evaluate_problem(data, t, q_work, v_work, PART_COUPLING, f0, mass_scratch)
    for j in range(n):
        d = _increment(q[j], fd_step[j])
        q_work[j] = q[j] + d
        v_work[j] = v[j] + alpha * d
        evaluate_problem(data, t, q_work, v_work, PART_COUPLING, f1, mass_scratch)
        for i in range(n):
            jac[i, j] = (f1[i] - f0[i]) / d
        q_work[j] = q[j]
        v_work[j] = v[j]
    for b in range(block_start.shape[0]):
        start = block_start[b]
        stop = start + block_size[b]
        evaluate_problem(data, t, q_work, v_work, b, f0, mass_scratch)
        for j in range(start, stop):
            d = _increment(q[j], fd_step[j])
            q_work[j] = q[j] + d
            v_work[j] = v[j] + alpha * d
            evaluate_problem(data, t, q_work, v_work, b, f1, mass_scratch)
            for i in range(start, stop):
                jac[i, j] += (f1[i] - f0[i]) / d
            q_work[j] = q[j]
            v_work[j] = v[j]


@njit(cache=True, _nrt=False)
def solve_acceleration(data, t, q, v, acc, force, mass, pivots, extents):
    """acc = M(q)^-1 f(t, q, v): the explicit form of the equations of motion (pivots and
    extents: scratch of `lu_factor`).

    Returns False when the mass matrix is singular.
    """
    evaluate_problem(data, t, q, v, PART_ALL, force, mass)
    if not lu_factor(mass, pivots, extents):
        return False
    copy_into(force, acc)
    lu_solve(mass, pivots, extents, acc)
    return True
