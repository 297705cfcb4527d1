"""Whirl frequencies of the free spinning flexible wheelset seen from the ground (Campbell diagram).

The free body (no supports, no forces) spinning steadily at Omega about its axle (body y) is
linearised from the same compiled FFRF functions the time integration uses
(`solver.flexible.ffrf`), in the body-frame quasi-velocities w = [v, omega, q_dot] plus q:

    M_bar(0) dw_dot = J_w dw + J_q dq - [0, 0, (K + Omega^2 K_G) dq + D dq_dot],   dq_dot = dw_f,

J_w, J_q the Jacobians of Q_bar_v at (v = 0, omega = Omega e_y, q = 0) by central differences
(exact here up to round-off: Q_bar_v is a polynomial of degree two in w and in q). Its complex
eigenvalues i omega_r are the whirl frequencies in the ROTATING body frame. K_G is the centrifugal
stress stiffening of the body file (zero for a file without it: spin softening only, which
lowers the whirls by a few per cent at 250-400 km/h and the torsion by far more); the
centrifugal static deflection is not part of the linearisation point.

Seen from the ground. A body-frame field Re(U(theta) e^{i omega_r t}) at material angle theta is
seen at the fixed angle alpha = theta - Omega t (flexwheelset/body.py: theta = spin at the bottom), so
its circumferential harmonic h (U_h e^{i h theta}) appears at omega_g = omega_r + h Omega, as a
wave travelling at d alpha/dt = -omega_g / h; the material travels at -Omega, so the whirl is
FORWARD when omega_g h Omega > 0. h is read from the eigenvector on the contact grid rings
(radial, axial, tangential components, FFT over theta). A mode without rotary inertia (Jeffcott
rotor) has omega_r = omega_0 -+ Omega and omega_g = omega_0 for both: a ground-frame split of
exactly +-f_spin would mean the Coriolis term is missing.

A body whose deformation stands in its yaw-roll frame (FfrfBody.rotating False, the wheelset
model "flexible-nonrotating", solver.flexible.ffrf.standing_inertia) is linearised in its
wheelset coordinates x = [R, roll, spin, yaw, q] instead (`linearised_standing_spin`): its modes
do not turn, so their frequencies are seen from the ground as they are (no h Omega).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg
from scipy.optimize import linear_sum_assignment

from solver.flexible.ffrf import (FfrfBody, ffrf_body_mass_matrix, ffrf_body_quadratic_velocity,
                                 modal_elastic_force, standing_inertia)

#: Two modes of the same circumferential harmonic closer than this (relative) are one bending
#: pair: mesh asymmetry splits a pair of an axisymmetric wheelset by far less, distinct modes of
#: a wheelset are tens of per cent apart (paper Table 1).
PAIR_TOLERANCE = 0.01

#: A root is elastic when its modal coordinates hold more than this share of its kinetic energy
#: (the rest being rigid translation and rotation of the free body).
ELASTIC_SHARE = 0.5


def spin_from_speed(speed_kmh, radius):
    """Spin rate (rad/s) of a wheel of rolling radius `radius` (m) at running speed `speed_kmh`
    (km/h) in pure rolling: Omega = V / (3.6 r)."""
    return np.asarray(speed_kmh, dtype=float) / (3.6 * radius)


def _velocity_forces(body: FfrfBody, w: np.ndarray, q: np.ndarray, damping: float) -> np.ndarray:
    """Q_bar_v(q, w) - [0, 0, (K + omega_y^2 K_G) q + damping D q_dot] of the free body:
    generalised forces (6 + n,), omega_y = w[4] the spin about the axle."""
    out = np.zeros(w.shape[0])
    ffrf_body_quadratic_velocity(body, q, w[0:3], w[3:6], w[6:], out)
    out[6:] -= (body.modal_stiffness * q + w[4] ** 2 * (body.geometric_stiffness @ q)
                + damping * body.modal_damping * w[6:])
    return out


def linearised_free_spin(body: FfrfBody, spin: float, include_damping: bool = False) -> tuple[np.ndarray, np.ndarray]:
    """First-order matrices (B, A) of the free body linearised about steady spin, B z_dot = A z.

    body FfrfBody; spin Omega in rad/s about the body y axis; include_damping adds the modal
    damping (off for the Campbell diagram: its frequencies are those of the conservative
    gyroscopic system, so at zero speed exactly the free-free ones; 1 % damping would lower
    them by zeta^2 / 2 = 5e-5). State z = [dw (6 + n), dq (n)], dw = [dv, domega, dq_dot] in
    body-frame components. Returns B, A of size 6 + 2n.
    """
    n = body.modal_stiffness.shape[0]
    size = 6 + n
    w0 = np.zeros(size)
    w0[4] = spin
    q0 = np.zeros(n)
    damping = 1.0 if include_damping else 0.0
    mass = np.zeros((size, size))
    ffrf_body_mass_matrix(body, q0, mass)
    step_w = 1e-3 * max(1.0, abs(spin))
    # a modal step that moves the body by ~1 um: m_ff ~ 1, so q ~ sqrt(mass) x displacement
    step_q = 1e-6 * np.sqrt(body.mass)
    jac_w = np.empty((size, size))
    jac_q = np.empty((size, n))
    for j in range(size):
        e = np.zeros(size)
        e[j] = step_w
        jac_w[:, j] = (_velocity_forces(body, w0 + e, q0, damping) - _velocity_forces(body, w0 - e, q0, damping)) / (2 * step_w)
    for j in range(n):
        e = np.zeros(n)
        e[j] = step_q
        jac_q[:, j] = (_velocity_forces(body, w0, q0 + e, damping) - _velocity_forces(body, w0, q0 - e, damping)) / (2 * step_q)
    b = np.eye(size + n)
    b[:size, :size] = mass
    a = np.zeros((size + n, size + n))
    a[:size, :size] = jac_w
    a[:size, size:] = jac_q
    a[size:, 6:size] = np.eye(n)
    return b, a


def _standing_forces(body: FfrfBody, x: np.ndarray, xdot: np.ndarray) -> np.ndarray:
    """Quadratic velocity vector and undamped modal elastic forces (6 + n,) of the free body
    whose deformation stands in the yaw-roll frame, at wheelset coordinates x and rates xdot."""
    out, modal = np.zeros(x.shape[0]), np.zeros(x.shape[0] - 6)
    standing_inertia(body, x, xdot, np.zeros((3, 3)), np.zeros((3, 3)), np.zeros((0, 0)), out,
                     False)
    modal_elastic_force(body, x[6:], np.zeros(modal.shape[0]), 0.0, modal)
    out[6:] += modal
    return out


def linearised_standing_spin(body: FfrfBody, spin: float) -> tuple[np.ndarray, np.ndarray]:
    """First-order matrices (B, A), B z_dot = A z, of the free body whose deformation stands in
    the yaw-roll frame, linearised about steady spin Omega (rad/s) at x = 0 in its wheelset
    coordinates: state z = [dx, dx_dot] (2 (6 + n)). Undamped, as `linearised_free_spin`.
    Central differences (steps 1e-6 of a coordinate, 1e-3 max(1, Omega) of a rate)."""
    size = 6 + body.modal_stiffness.shape[0]
    x0, v0 = np.zeros(size), np.zeros(size)
    v0[4] = spin
    mass = np.zeros((size, size))
    standing_inertia(body, x0, v0, np.zeros((3, 3)), np.zeros((3, 3)), mass, np.zeros(size), True)
    step_x, step_v = 1e-6, 1e-3 * max(1.0, abs(spin))
    jac_x, jac_v = np.empty((size, size)), np.empty((size, size))
    for j in range(size):
        e = np.zeros(size)
        e[j] = step_x
        jac_x[:, j] = (_standing_forces(body, x0 + e, v0) - _standing_forces(body, x0 - e, v0)) / (2 * step_x)
        e[j] = step_v
        jac_v[:, j] = (_standing_forces(body, x0, v0 + e) - _standing_forces(body, x0, v0 - e)) / (2 * step_v)
    b = np.eye(2 * size)
    b[size:, size:] = mass
    a = np.zeros((2 * size, 2 * size))
    a[:size, size:] = np.eye(size)
    a[size:, :size] = jac_x
    a[size:, size:] = jac_v
    return b, a


def held_spin_modal_rates(body: FfrfBody, omega: np.ndarray, state: np.ndarray, out: np.ndarray) -> None:
    """Rates of the modal state [q, q_dot] (2n,) with the frame turning at the constant body-frame
    rate `omega` (3,) rad/s and its origin at rest (the frame motion prescribed): m_ff q_ddot =
    Q_bar_v,f - (K + omega_y^2 K_G) q - D q_dot. out (2n,) written. For energy checks and the
    held-frame spectrum."""
    n = body.modal_stiffness.shape[0]
    q, qdot = state[:n], state[n:]
    forces = np.zeros(6 + n)
    ffrf_body_quadratic_velocity(body, q, np.zeros(3), omega, qdot, forces)
    modal = (forces[6:] - body.modal_stiffness * q - omega[1] ** 2 * (body.geometric_stiffness @ q)
             - body.modal_damping * qdot)
    out[:n] = qdot
    out[n:] = np.linalg.solve(body.modal_mass, modal)


def held_spin_modal_matrix(body: FfrfBody, omega: np.ndarray) -> np.ndarray:
    """Jacobian (2n, 2n) of `held_spin_modal_rates` (central differences; the rates are affine in
    the state, so exact up to round-off)."""
    n = body.modal_stiffness.shape[0]
    jac = np.empty((2 * n, 2 * n))
    plus, minus = np.zeros(2 * n), np.zeros(2 * n)
    step = 1e-6
    for j in range(2 * n):
        e = np.zeros(2 * n)
        e[j] = step
        held_spin_modal_rates(body, omega, e, plus)
        held_spin_modal_rates(body, omega, -e, minus)
        jac[:, j] = (plus - minus) / (2 * step)
    return jac


@dataclass
class WhirlBasis:
    """Circumferential harmonics of the modal fields on the contact grid rings.

    coefficients  (S, n_theta, 3, n) complex: FFT over theta of the radial, axial and tangential
                  modal translations at S stations (both wheels), coefficient of e^{i h theta}
    harmonics     (n_theta,) signed harmonic number h of each FFT bin
    """

    coefficients: np.ndarray
    harmonics: np.ndarray

    @classmethod
    def from_grids(cls, grids, n_modes: int) -> "WhirlBasis":
        """From the `flexwheelset.body.ContactGrid`s of a body (theta equally spaced on [0, 2 pi))."""
        blocks = []
        for grid in grids:
            theta = np.asarray(grid.theta)
            phi = np.asarray(grid.phi)[..., :n_modes]  # (n_y, n_theta, 3, n), body frame x, y, z
            radial = np.sin(theta)[None, :, None] * phi[:, :, 0] - np.cos(theta)[None, :, None] * phi[:, :, 2]
            tangential = np.cos(theta)[None, :, None] * phi[:, :, 0] + np.sin(theta)[None, :, None] * phi[:, :, 2]
            cylindrical = np.stack([radial, phi[:, :, 1], tangential], axis=2)
            blocks.append(np.fft.fft(cylindrical, axis=1) / len(theta))
        n_theta = blocks[0].shape[1]
        return cls(np.concatenate(blocks), np.rint(np.fft.fftfreq(n_theta, 1.0 / n_theta)).astype(int))

    def harmonic(self, modal_vector: np.ndarray) -> int:
        """Dominant signed harmonic h of the field of a (complex) modal vector (n,)."""
        field = self.coefficients @ modal_vector  # (S, n_theta, 3)
        energy = np.sum(np.abs(field) ** 2, axis=(0, 2))
        return int(self.harmonics[np.argmax(energy)])

    def mode_harmonic(self, mode: int) -> int:
        """|h| of a real mode (its +h and -h carry the same energy)."""
        return abs(self.harmonic(np.eye(self.coefficients.shape[3])[mode]))


@dataclass
class Root:
    """One elastic root of the free spinning body."""

    rotating_hz: float  # frequency in the body frame
    ground_hz: float  # frequency seen from a point fixed in space
    direction: int  # +1 forward whirl, -1 backward, 0 none (h = 0 or no spin)
    participation: np.ndarray  # (n,) share of each mode in the root's modal kinetic energy


def free_spin_roots(body: FfrfBody, basis: WhirlBasis, spin: float) -> list[Root]:
    """Elastic roots of the free body at spin Omega (rad/s), with their ground-frame frequency
    (a body whose deformation stands in the yaw-roll frame: its own frequency, no whirl)."""
    n = body.modal_stiffness.shape[0]
    if body.rotating:
        b, a = linearised_free_spin(body, spin)
        rates, modal_part, turning = slice(0, 6 + n), slice(6 + n, None), spin
    else:
        b, a = linearised_standing_spin(body, spin)
        rates, modal_part, turning = slice(6 + n, None), slice(6, 6 + n), 0.0
    values, vectors = scipy.linalg.eig(a, b)
    mass = b[rates, rates]
    roots = []
    for value, vector in zip(values, vectors.T):
        omega_r = value.imag
        if not np.isfinite(omega_r) or omega_r <= 1e-9 * np.sqrt(body.modal_stiffness.max()):
            continue
        w = vector[rates]
        total = np.real(np.conj(w) @ mass @ w)
        modal = np.real(np.conj(w[6:]) @ body.modal_mass @ w[6:])
        if total <= 0 or modal / total < ELASTIC_SHARE:
            continue
        q = vector[modal_part]
        h = basis.harmonic(q)
        omega_g = omega_r + h * turning
        direction = int(np.sign(omega_g * h * turning))
        weights = np.abs(q) ** 2 * np.diag(body.modal_mass)
        roots.append(Root(omega_r / (2 * np.pi), abs(omega_g) / (2 * np.pi), direction, weights / weights.sum()))
    return roots


@dataclass
class WhirlLine:
    """Ground-frame frequencies of one mode (a bending pair: forward and backward whirl; a mode
    without a pair: one list) against the spin rates of the diagram; NaN where not found."""

    mode: str
    forward_hz: np.ndarray | None = None
    backward_hz: np.ndarray | None = None
    frequency_hz: np.ndarray | None = None


def mode_groups(frequencies_hz, basis: WhirlBasis) -> list[list[int]]:
    """Modes grouped into degenerate pairs (same harmonic |h| >= 1, frequencies within
    PAIR_TOLERANCE) and single modes, in the file's order."""
    groups, k = [], 0
    n = len(frequencies_hz)
    while k < n:
        h = basis.mode_harmonic(k)
        if (k + 1 < n and h >= 1 and basis.mode_harmonic(k + 1) == h
                and abs(frequencies_hz[k + 1] - frequencies_hz[k]) <= PAIR_TOLERANCE * frequencies_hz[k]):
            groups.append([k, k + 1])
            k += 2
        else:
            groups.append([k])
            k += 1
    return groups


def campbell_diagram(body: FfrfBody, basis: WhirlBasis, frequencies_hz, labels, spins) -> list[WhirlLine]:
    """Whirl lines of the free spinning body over the spin rates `spins` (rad/s).

    body FfrfBody; basis WhirlBasis of its grids; frequencies_hz, labels of the retained modes.
    Each root is given to the mode group holding most of its modal energy (an optimal
    assignment, one root per mode); within a pair the forward whirl is the root whose wave turns
    with the spin (when the spin is zero or the direction is not clear, the higher frequency).
    """
    groups = mode_groups(frequencies_hz, basis)
    slots = [g for g, group in enumerate(groups) for _ in group]
    results = [np.full((len(spins), len(group)), np.nan) for group in groups]
    for s, spin in enumerate(spins):
        roots = free_spin_roots(body, basis, float(spin))
        if not roots:
            continue
        share = np.array([[root.participation[groups[g]].sum() for g in slots] for root in roots])
        rows, cols = linear_sum_assignment(-share)
        assigned = {g: [] for g in range(len(groups))}
        for r, c in zip(rows, cols):
            assigned[slots[c]].append(roots[r])
        for g, found in assigned.items():
            if len(groups[g]) == 2 and len(found) == 2:
                first, second = found
                if first.direction == second.direction:
                    forward_first = first.ground_hz >= second.ground_hz
                else:
                    forward_first = first.direction > second.direction
                forward, backward = (first, second) if forward_first else (second, first)
                results[g][s] = [forward.ground_hz, backward.ground_hz]
            elif len(found) == len(groups[g]) == 1:
                results[g][s, 0] = found[0].ground_hz
    lines = []
    for group, values in zip(groups, results):
        label = " / ".join(dict.fromkeys(labels[k] for k in group))  # a pair with one label once
        if len(group) == 2:
            lines.append(WhirlLine(label, forward_hz=values[:, 0], backward_hz=values[:, 1]))
        else:
            lines.append(WhirlLine(label, frequency_hz=values[:, 0]))
    return lines


@dataclass
class Campbell:
    """The Campbell diagram of a body file: running speeds (km/h), the rolling radius (m),
    spin frequencies (Hz) and the whirl lines."""

    speeds_kmh: np.ndarray
    radius_m: float
    spin_hz: np.ndarray
    lines: list

    def marks(self, s: int) -> list[tuple[str, float]]:
        """(label, Hz) of every whirl frequency found at the ``s``-th speed: a pair as its
        forward (F) and backward (B) whirl."""
        marks = []
        for line in self.lines:
            pairs = ([(line.mode, line.frequency_hz)] if line.frequency_hz is not None else
                     [(f"{line.mode} F", line.forward_hz), (f"{line.mode} B", line.backward_hz)])
            marks += [(label, float(values[s])) for label, values in pairs
                      if np.isfinite(values[s])]
        return marks


def body_campbell(body_file, speeds_kmh, radius=None, n_modes=None, rotating=True) -> Campbell:
    """The Campbell diagram of the body file ``body_file`` (`fe2modal convert`) at the
    running speeds ``speeds_kmh``; radius: rolling radius (m), default the body's nominal
    one; n_modes: the first modes retained (default all); rotating False: the deformation
    stands in the yaw-roll frame (wheelset model "flexible-nonrotating"). InputError for a
    bad choice."""
    from flexwheelset.body import read_body
    from flexwheelset.errors import InputError
    from solver.flexible.ffrf import prepare_ffrf
    from solver.flexible.grid import prepare_grid

    body = read_body(body_file, require_grid=True)
    n = body.n_modes if n_modes is None else n_modes
    if n < 1 or n > body.n_modes:
        raise InputError(f"{body_file}: --modes {n_modes}: the body file holds {body.n_modes} "
                         f"modes (choose 1..{body.n_modes})")
    radius = body.nominal_radius if radius is None else radius
    if not radius > 0:
        raise InputError(f"--radius {radius}: the rolling radius must be > 0 m")
    for side in ("left", "right"):
        prepare_grid(body.grids[side], n, where=f"{body_file}: grid/{side}")
    ffrf = prepare_ffrf(body, n, rotating=rotating)
    basis = WhirlBasis.from_grids([body.grids["left"], body.grids["right"]], n)
    speeds_kmh = np.asarray(speeds_kmh, dtype=float)
    spins = spin_from_speed(speeds_kmh, radius)
    lines = campbell_diagram(ffrf, basis, body.frequencies_hz[:n], body.mode_labels[:n], spins)
    return Campbell(speeds_kmh, float(radius), spins / (2 * np.pi), lines)
