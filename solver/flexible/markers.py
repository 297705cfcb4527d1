"""The axlebox force elements on the flexible axle: journal markers in the vehicle (paper
eqs. 6-7: a force element acts at a marker point of the body, which for a flexible body moves
with the elastic displacement; fe2modal/markers.py builds the markers of the body file).

Binding (`bind_journals`, once when the vehicle is assembled): an end of a force element on a
flexible wheelset is bound to the nearest journal marker when its attachment point lies within
JOURNAL_REACH_M of the journal centre. The axlebox springs and dampers of the presets sit at
the journal centres (solver.vehicle.presets: at +-primary_half_spacing on the axle axis, 1.0 m,
and the journals of `fe2modal mesh` are 2.000 m apart); a point farther from both journals
(the rig's spring at the axle centre) acts on the rigid coordinates only, and so does every
element of a body file without markers.

Kinematics of a bound point: the axlebox rides on the journal's bearing. It moves with the
journal centre's elastic displacement and turns with the journal's elastic rotation except
about the axle (the bearing lets the axle turn: no torsion reaches the axlebox, as no spin
moment reaches the axle in solver.dynamics.system._add_body_force). In the wheelset frame
without spin, S = Ry(spin) turning the rotating body frame into it, P = diag(1, 0, 1):

    delta = S Phi q,                               rho = P S Psi q,
    delta_dot = S Phi q_dot + spin_rate e_y x delta,
    rho_dot = P (S Psi q_dot + spin_rate e_y x S Psi q),
    point: e = delta + rho x c,   e_dot = delta_dot + rho_dot x c,

c the attachment point minus the journal centre; to first order in the small roll and yaw
like the rigid part of the point (system._body_point). A deflection standing still under the
axlebox has e_dot = 0 however fast the axle turns through it (S Phi q is then constant).
The generalized modal force of a force F and moment M on the wheelset at the point is their
virtual work on delta e and delta rho:

    Q = Phi^T S^T F + Psi^T S^T P (M + c x F).

With the deformation standing in the yaw-roll frame (wheelset model "flexible-nonrotating",
solver.flexible.ffrf) S is the identity and the spin_rate terms are absent.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

from flexwheelset.errors import InputError
from solver.flexible.grid import turn_by_spin

#: Largest distance (m) from a journal centre of an element's attachment point bound to it.
JOURNAL_REACH_M = 0.2

SIDES = ("left", "right")


class Journals(NamedTuple):
    """The journal markers of a body file, the first n modes (`prepare_journals`).

    position (2, 3) journal centres, left and right, body frame, m; phi, psi (2, 3, n) their
    modal translations (m) and rotations (rad) per unit q, body frame.
    """

    position: np.ndarray
    phi: np.ndarray
    psi: np.ndarray


class JournalBinding(NamedTuple):
    """The force-element ends bound to journals, flat for the compiled per-step path.

    phi, psi (2, 3, n) the journals' modal matrices (n = 0 in a rigid run, zeros when the
    body file has no markers); side (ne, 2) int64 journal (0 left, 1 right, -1 none) of end a
    (column 0) and end b (column 1) of each element; arm (ne, 2, 3) the attachment point
    minus the journal centre, m; rotating False: the deformation stands in the yaw-roll frame
    (S = I, no spin_rate terms); work (4, 3) scratch.
    """

    phi: np.ndarray
    psi: np.ndarray
    side: np.ndarray
    arm: np.ndarray
    rotating: bool
    work: np.ndarray


def prepare_journals(body, n_modes: int, where: str) -> Journals | None:
    """`Journals` of a `flexwheelset.body.FlexibleBody`, its first n_modes modes; None when the
    file has no markers. InputError (naming ``where``) for one journal only or a marker of
    the wrong shape."""
    if not body.markers:
        return None
    if set(body.markers) != set(SIDES):
        raise InputError(f"{where}: journal markers for {sorted(body.markers)} only, expected left and right")
    arrays = []
    for name in ("position", "phi", "psi"):
        arrays.append(np.array([np.asarray(getattr(body.markers[s], name), dtype=np.float64) for s in SIDES]))
    position, phi, psi = arrays
    if position.shape != (2, 3) or phi.ndim != 3 or phi.shape[1] != 3 or phi.shape[2] < n_modes or psi.shape != phi.shape:
        raise InputError(f"{where}: journal markers of shape {phi.shape} and {psi.shape}, expected (3, >= {n_modes}) each")
    return Journals(position, np.ascontiguousarray(phi[..., :n_modes]), np.ascontiguousarray(psi[..., :n_modes]))


def bind_journals(journals: Journals | None, levers: np.ndarray, on_flexible: np.ndarray,
                  n_modes: int, rotating: bool = True) -> JournalBinding:
    """Bind each element end on a flexible wheelset to its nearest journal within JOURNAL_REACH_M.

    journals  the body's markers (None: bind nothing); levers (ne, 2, 3) attachment points of
    ends a and b from their body's reference point (the wheelset's centre on the axle), m;
    on_flexible (ne, 2) bool, the end is on a flexible wheelset; n_modes of the wheelsets;
    rotating False: their deformation stands in the yaw-roll frame (JournalBinding.rotating).
    """
    ne = levers.shape[0]
    side = np.full((ne, 2), -1, dtype=np.int64)
    arm = np.zeros((ne, 2, 3))
    if journals is None:
        phi = psi = np.zeros((2, 3, n_modes))
    else:
        phi, psi = journals.phi, journals.psi
        offsets = levers[:, :, None, :] - journals.position[None, None, :, :]  # (ne, 2, journal, 3)
        distance = np.linalg.norm(offsets, axis=3)
        nearest = np.argmin(distance, axis=2)
        bound = on_flexible & (np.take_along_axis(distance, nearest[..., None], axis=2)[..., 0] <= JOURNAL_REACH_M)
        side[bound] = nearest[bound]
        arm[bound] = np.take_along_axis(offsets, nearest[..., None, None], axis=2)[..., 0, :][bound]
    return JournalBinding(np.ascontiguousarray(phi), np.ascontiguousarray(psi), side, arm,
                          bool(rotating), np.zeros((4, 3)))


@njit(cache=True, inline="always")
def add_journal_motion(binding, e, end, body_start, body, q, v, position, velocity, rotation,
                       rotation_rate):
    """Add the elastic motion of end ``end`` (0: a, 1: b) of element e when it is bound to a
    journal: its displacement e and rate e_dot to position and velocity (m, m/s), the journal's
    rotation rho and rate to rotation and rotation_rate (rad, rad/s), all (3,) in the
    wheelset's frame without spin; body_start (nb,) first coordinate of each body, body the
    wheelset's index, q, v (all coordinates) the state. Nothing for an unbound end."""
    side = binding.side[e, end]
    if side < 0:
        return
    st = body_start[body]
    n = binding.phi.shape[2]
    spin, spin_rate = (q[st + 4], v[st + 4]) if binding.rotating else (0.0, 0.0)
    c, s = np.cos(spin), np.sin(spin)
    work = binding.work  # rows: Phi q, Psi q, Phi q_dot, Psi q_dot (body frame, then turned)
    for i in range(3):
        d = r = dd = dr = 0.0
        for k in range(n):
            d += binding.phi[side, i, k] * q[st + 6 + k]
            r += binding.psi[side, i, k] * q[st + 6 + k]
            dd += binding.phi[side, i, k] * v[st + 6 + k]
            dr += binding.psi[side, i, k] * v[st + 6 + k]
        work[0, i], work[1, i], work[2, i], work[3, i] = d, r, dd, dr
    for row in range(4):
        turn_by_spin(c, s, work[row])
    # spin_rate e_y x (delta, S Psi q) = spin_rate (z, 0, -x)
    work[2, 0] += spin_rate * work[0, 2]
    work[2, 2] -= spin_rate * work[0, 0]
    work[3, 0] += spin_rate * work[1, 2]
    work[3, 2] -= spin_rate * work[1, 0]
    work[1, 1] = 0.0  # the bearing: no rotation about the axle
    work[3, 1] = 0.0
    arm = binding.arm[e, end]
    rho, rate = work[1], work[3]
    position[0] += work[0, 0] + rho[1] * arm[2] - rho[2] * arm[1]
    position[1] += work[0, 1] + rho[2] * arm[0] - rho[0] * arm[2]
    position[2] += work[0, 2] + rho[0] * arm[1] - rho[1] * arm[0]
    velocity[0] += work[2, 0] + rate[1] * arm[2] - rate[2] * arm[1]
    velocity[1] += work[2, 1] + rate[2] * arm[0] - rate[0] * arm[2]
    velocity[2] += work[2, 2] + rate[0] * arm[1] - rate[1] * arm[0]
    for i in range(3):
        rotation[i] += rho[i]
        rotation_rate[i] += rate[i]


@njit(cache=True, inline="always")
def add_journal_modal_force(binding, e, end, body_start, body, q, force, moment, sign,
                            generalized):
    """Add sign Q = sign (Phi^T S^T F + Psi^T S^T P (M + c x F)) to the modal generalized forces
    of the wheelset ``body`` when end ``end`` of element e is bound to a journal.

    force, moment (3,) on the wheelset at the point, its frame without spin (N, N m);
    generalized (all coordinates) incremented; body_start, q as for `add_journal_motion`."""
    side = binding.side[e, end]
    if side < 0:
        return
    st = body_start[body]
    arm = binding.arm[e, end]
    spin = q[st + 4] if binding.rotating else 0.0
    c, s = np.cos(spin), np.sin(spin)
    # P (M + c x F): no moment about the axle passes the bearing
    gx = moment[0] + arm[1] * force[2] - arm[2] * force[1]
    gz = moment[2] + arm[0] * force[1] - arm[1] * force[0]
    # S^T into the rotating body frame
    fx, fy, fz = c * force[0] - s * force[2], force[1], s * force[0] + c * force[2]
    mx, mz = c * gx - s * gz, s * gx + c * gz
    phi, psi = binding.phi[side], binding.psi[side]
    for k in range(phi.shape[1]):
        generalized[st + 6 + k] += sign * (phi[0, k] * fx + phi[1, k] * fy + phi[2, k] * fz
                                           + psi[0, k] * mx + psi[2, k] * mz)
