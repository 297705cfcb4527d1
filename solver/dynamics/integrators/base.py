"""One interface for every time integrator (as scipy.integrate's OdeSolver).

A `Problem` is the second-order system M(q) q'' = f(t, q, q') given by compiled functions;
an `Integrator` advances it with a fixed step and reports how each step went.
"""

from dataclasses import dataclass, field

import numpy as np
from numba import types
from numba.extending import overload

#: Step status codes returned by the compiled advance functions.
STEP_OK = 0
STEP_NEWTON_FAILED = 1
STEP_SINGULAR = 2
STEP_STOPPED = 3  # the problem asked to stop (e.g. a derailment limit), see `Problem.commit`


def evaluate_problem(data, t, q, v, part, force, mass):
    """Compiled dispatch to the ``evaluate`` of the problem whose data ``data`` is (see
    `register_problem`); callable only from compiled code."""
    raise NotImplementedError("evaluate_problem is resolved at compile time")


def commit_problem(data, t, q, v):
    """Compiled dispatch to the ``commit`` of the problem whose data ``data`` is."""
    raise NotImplementedError("commit_problem is resolved at compile time")


def register_problem(data_class, evaluate, commit):
    """Make the compiled integrators call ``evaluate`` and ``commit`` for data of the
    NamedTuple class ``data_class``.

    The integrators reach a problem's functions through these overloads rather than through
    function arguments, because numba cannot cache code that takes functions as arguments
    (it would recompile every integrator in every process, about a minute).
    """

    def matches(data):
        return isinstance(data, types.BaseNamedTuple) and data.instance_class is data_class

    @overload(evaluate_problem, jit_options={"cache": True}, inline="always")
    def _evaluate(data, t, q, v, part, force, mass):
        if matches(data):
            return lambda data, t, q, v, part, force, mass: evaluate(data, t, q, v, part,
                                                                      force, mass)

    @overload(commit_problem, jit_options={"cache": True}, inline="always")
    def _commit(data, t, q, v):
        if matches(data):
            return lambda data, t, q, v: commit(data, t, q, v)


@dataclass(frozen=True)
class Problem:
    """A mechanical system M(q) q'' = f(t, q, q') as compiled functions on flat arrays.

    evaluate(data, t, q, v, part, force, mass): njit; writes the generalized forces f (all of
        them for ``part = PART_ALL``, only the coupling forces for ``PART_COUPLING``, only
        block ``part``'s local forces for ``part >= 0``) into ``force`` and, for PART_ALL,
        the mass matrix into ``mass`` (n x n). Must not allocate.
    commit(data, t, q, v): njit; called once after every accepted step (internal states of
        force elements move on, events are recorded); returns True to stop the run.
    data: the NamedTuple of arrays both functions work on; its class must be registered
        with `register_problem` (so the compiled integrators find the two functions).
    block_start, block_size: coordinate blocks whose local forces depend only on their own
        coordinates (one per wheelset; empty for a system without contact).
    mass_blocks: int64[k, 2] rows (first coordinate, size) of diagonal blocks outside which
        the mass matrix is zero (one per body: inertia couples only a body's own
        coordinates); empty: a dense mass matrix. The integrators skip the zeros.
    fd_step: finite-difference perturbation per coordinate (its unit), eqs. 26-27.
    scale: typical size of each coordinate; Newton converges when every correction is below
        ``newton_tol * scale``.
    """

    evaluate: object
    commit: object
    data: tuple
    fd_step: np.ndarray
    scale: np.ndarray
    block_start: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    block_size: np.ndarray = field(default_factory=lambda: np.zeros(0, dtype=np.int64))
    mass_blocks: np.ndarray = field(default_factory=lambda: np.zeros((0, 2), dtype=np.int64))

    @property
    def n(self) -> int:
        """Number of coordinates."""
        return self.fd_step.shape[0]

    def mass_columns(self) -> np.ndarray:
        """int64[n, 2]: the columns first..last + 1 of each row of the mass matrix that may
        be nonzero (its block of ``mass_blocks``; all columns without blocks)."""
        columns = np.zeros((self.n, 2), dtype=np.int64)
        columns[:, 1] = self.n
        for first, size in self.mass_blocks:
            columns[first:first + size] = (first, first + size)
        return columns


@dataclass
class StepStats:
    """Counters of an integrator since its start (for the benchmark's cost split)."""

    steps: int = 0
    newton_iterations: int = 0
    jacobian_updates: int = 0


class Integrator:
    """Fixed-step integrator of a `Problem`; methods subclass this.

    After construction ``t``, ``q``, ``v`` and ``a`` hold the state; `advance(n)` takes n
    steps and returns ``(status, steps_taken)`` with a status code of this module.
    """

    name = ""

    def __init__(self, problem: Problem, t0: float, q0, v0, dt: float):
        if not dt > 0.0:
            raise ValueError(f"time step must be positive, got {dt}")
        self.problem = problem
        self.dt = float(dt)
        self.t = float(t0)
        self.q = np.array(q0, dtype=np.float64)
        self.v = np.array(v0, dtype=np.float64)
        self.a = np.zeros_like(self.q)
        self.stats = StepStats()

    def advance(self, n_steps: int):
        raise NotImplementedError
