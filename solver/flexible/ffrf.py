"""Floating frame of reference (FFRF) equations of a flexible body from its inertia invariants.

Kinematics (paper eqs. 2 and 5): a material point of undeformed body-frame position u moves to

    r = R + A (u + Phi(u) q),

R the frame origin, A its orientation, Phi the modal matrix, q the modal coordinates. The
kinetic energy T = 1/2 int rho |r_dot|^2 dV is a quadratic form whose coefficients are the six
inertia invariants of the body file (flexwheelset/body.py; Shabana, Dynamics of Multibody Systems,
3rd ed., ch. 5, eqs. 5.94-5.130): nothing here knows the mesh.

Two forms are provided, both compiled (njit), writing into caller-owned arrays:

1. Body-frame quasi-velocities w = [v, omega, q_dot]: v the velocity of the frame origin and
   omega the angular velocity, both in BODY components. The mass matrix M_bar(q) then depends on
   q only and the equations read M_bar w_dot = Q_bar_v + Q_bar_e (Newton-Euler with the
   deformation; D'Alembert on r_ddot = A[v_dot + omega x v + omega_dot x u_bar
   + omega x (omega x u_bar) + 2 omega x Phi q_dot + Phi q_ddot], u_bar = u + Phi q).
   This is the general seam: any coordinates x with w = L(x) x_dot give
   M = L^T M_bar L and Q_v = L^T (Q_bar_v - M_bar L_dot x_dot) (projection of the virtual work).
2. The wheelset coordinates of paper section 3.2, x = [R_x, R_y, R_z, phi, theta, psi, q]
   with R in an inertial frame and A = Rz(psi) Rx(phi) Ry(theta) (docs/user-guide.md, Conventions).
   On a straight track R = (s, y, z); the track-frame terms of a curve are the vehicle's part.

The gyroscopic (Coriolis) coupling of a degenerate bending pair is the term
2 int rho Phi^T (omega x Phi) q_dot and the spin softening the part of
-int rho Phi^T omega x (omega x Phi q): both come from the modal second moment E, not from added
terms. The centrifugal stress stiffening that balances the spin softening in a real wheelset
is the modal geometric stiffness K_G of the body file (fe2modal/stiffening.py): the modal
stiffness at spin Omega about the axle is K + Omega^2 K_G (`modal_elastic_force`), zero for a
body file without it.

Invariant names and index order as in flexwheelset/body.py:
    S   = first_moment (3,), S2 = second_moment (3, 3), Sbar = modal_first_moment (3, n),
    C[i, j, k] = int rho u_i Phi_jk, E[k, l, i, j] = int rho Phi_ik Phi_jl.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

from flexwheelset.errors import InputError


class FfrfBody(NamedTuple):
    """Flat arrays of one flexible body, prepared once (`prepare_ffrf`); SI units.

    mass                 kg
    first_moment         (3,) kg m
    second_moment        (3, 3) kg m^2
    modal_first_moment   (3, n) kg m per unit q
    coupling             (3, 3, n) C[i, j, k] = int rho u_i Phi_jk
    modal_second_moment  (n, n, 3, 3) E[k, l, i, j] = int rho Phi_ik Phi_jl
    modal_mass           (n, n) trace of E over i = j (identity when mass-normalised)
    modal_stiffness      (n,) N/m per unit q, (2 pi f)^2 times the modal mass
    geometric_stiffness  (n, n) K_G, modal stiffness per (rad/s)^2 of spin about the body y
                         axis (centrifugal stress stiffening; zeros when the file has none)
    modal_damping        (n,) N s/m per unit q, 2 zeta omega times the modal mass
    rotating             True: the deformation turns with the body frame A (the FFRF body,
                         wheelset model "flexible"); False: it stands in the wheelset's
                         yaw-roll frame (model "flexible-nonrotating", `standing_inertia`)
    work_*               scratch of the compiled functions (no allocation per call): the
                         deformed coupling (3, 3, n), inertia (3, 3), M_bar (6 + n, 6 + n),
                         L_dot x_dot (6 + n,), body-frame v and omega (3,); of the standing
                         model's: coordinates and rates (4, 6 + n), a mass matrix
                         (6 + n, 6 + n) and a vector (6 + n,)
    """

    mass: float
    first_moment: np.ndarray
    second_moment: np.ndarray
    modal_first_moment: np.ndarray
    coupling: np.ndarray
    modal_second_moment: np.ndarray
    modal_mass: np.ndarray
    modal_stiffness: np.ndarray
    geometric_stiffness: np.ndarray
    modal_damping: np.ndarray
    rotating: bool
    work_coupling: np.ndarray
    work_inertia: np.ndarray
    work_mass: np.ndarray
    work_vector: np.ndarray
    work_velocity: np.ndarray
    work_omega: np.ndarray
    work_state: np.ndarray
    work_block: np.ndarray
    work_rigid: np.ndarray


def prepare_ffrf(body, n_modes: int | None = None, damping_ratio: float | None = None,
                 rotating: bool = True) -> FfrfBody:
    """Flat FFRF arrays of the first `n_modes` modes of a `flexwheelset.body.FlexibleBody`.

    body           the reduced body (`flexwheelset.body.read_body`)
    n_modes        number of retained modes (the first ones of the file); None keeps all
    damping_ratio  modal damping as a ratio of critical for every mode; None takes the file's
    rotating       False: the deformation stands in the yaw-roll frame (FfrfBody.rotating)
    The geometric stiffness is the file's (`fe2modal convert --stress-stiffening`), zeros for a
    file without it (spin softening only).
    Raises InputError when more modes are asked than the file holds.
    """
    available = body.n_modes
    n = available if n_modes is None else int(n_modes)
    if n < 0 or n > available:
        raise InputError(f"{n_modes} modes asked, the body file holds {available} (choose 0..{available})")
    inv = body.invariants
    mass = float(np.asarray(inv["mass"]))
    modal_second = np.ascontiguousarray(inv["modal_second_moment"][:n, :n], dtype=np.float64)
    modal_mass = np.einsum("klii->kl", modal_second)
    omega = 2.0 * np.pi * np.asarray(body.frequencies_hz[:n], dtype=np.float64)
    zeta = (np.asarray(body.modal_damping[:n], dtype=np.float64) if damping_ratio is None
            else np.full(n, float(damping_ratio)))
    if np.any(zeta < 0.0):
        raise InputError(f"modal damping ratio must be >= 0, got {zeta.min()}")
    diagonal_mass = np.diag(modal_mass).copy()
    return FfrfBody(
        mass=mass,
        first_moment=np.ascontiguousarray(inv["first_moment"], dtype=np.float64),
        second_moment=np.ascontiguousarray(inv["second_moment"], dtype=np.float64),
        modal_first_moment=np.ascontiguousarray(inv["modal_first_moment"][:, :n], dtype=np.float64),
        coupling=np.ascontiguousarray(inv["coupling"][:, :, :n], dtype=np.float64),
        modal_second_moment=modal_second,
        modal_mass=np.ascontiguousarray(modal_mass),
        modal_stiffness=np.ascontiguousarray(np.asarray(body.modal_stiffness[:n], dtype=np.float64)),
        geometric_stiffness=(np.zeros((n, n)) if getattr(body, "geometric_stiffness", None) is None
                             else np.ascontiguousarray(body.geometric_stiffness[:n, :n], dtype=np.float64)),
        modal_damping=2.0 * zeta * omega * diagonal_mass,
        rotating=bool(rotating),
        work_coupling=np.zeros((3, 3, n)),
        work_inertia=np.zeros((3, 3)),
        work_mass=np.zeros((6 + n, 6 + n)),
        work_vector=np.zeros(6 + n),
        work_velocity=np.zeros(3),
        work_omega=np.zeros(3),
        work_state=np.zeros((4, 6 + n)),
        work_block=np.zeros((6 + n, 6 + n)),
        work_rigid=np.zeros(6 + n),
    )


# ---------------------------------------------------------------------------------------------
# Invariants of the deformed body (Shabana eqs. 5.110-5.116, written with C and E)


@njit(cache=True, inline="always")
def deformed_coupling(body, q, out):
    """Coupling of the deformed body: out[b, c, k] = int rho u_bar_b Phi_ck = C[b, c, k] + sum_l E[l, k, b, c] q_l.

    body  FfrfBody; q (n,) modal coordinates; out (3, 3, n) written.
    """
    n = q.shape[0]
    for k in range(n):
        for b in range(3):
            for c in range(3):
                value = body.coupling[b, c, k]
                for m in range(n):
                    value += body.modal_second_moment[m, k, b, c] * q[m]
                out[b, c, k] = value


@njit(cache=True, inline="always")
def deformed_inertia(body, q, cq, out):
    """Inertia tensor about the frame origin of the deformed body, int rho (|u_bar|^2 I - u_bar u_bar^T).

    body FfrfBody; q (n,); cq (3, 3, n) from `deformed_coupling`; out (3, 3) written, kg m^2.
    The second moment is S2 + sum_k q_k (C_k^T + Cq_k) (the q q term split evenly).
    """
    n = q.shape[0]
    for i in range(3):
        for j in range(3):
            value = body.second_moment[i, j]
            for k in range(n):
                value += q[k] * (body.coupling[j, i, k] + cq[i, j, k])
            out[i, j] = -value
    trace = -(out[0, 0] + out[1, 1] + out[2, 2])
    for i in range(3):
        out[i, i] += trace


@njit(cache=True, inline="always")
def ffrf_body_mass_matrix(body, q, out):
    """Mass matrix M_bar(q) in the body-frame quasi-velocities w = [v, omega, q_dot].

    body FfrfBody; q (n,) modal coordinates; out (6 + n, 6 + n) written (kg, kg m, kg m^2).
    Blocks (Shabana eq. 5.128 in body components): [[m I, -S_t~, Sbar], [S_t~, I_bar, I_thf],
    [Sbar^T, I_thf^T, m_ff]] with S_t = S + Sbar q, I_bar the deformed inertia and
    I_thf[:, k] = int rho u_bar x Phi_k.
    """
    n = q.shape[0]
    cq = body.work_coupling
    deformed_coupling(body, q, cq)
    for i in range(6 + n):
        for j in range(6 + n):
            out[i, j] = 0.0
    st0 = body.first_moment[0]
    st1 = body.first_moment[1]
    st2 = body.first_moment[2]
    for k in range(n):
        st0 += body.modal_first_moment[0, k] * q[k]
        st1 += body.modal_first_moment[1, k] * q[k]
        st2 += body.modal_first_moment[2, k] * q[k]
    for i in range(3):
        out[i, i] = body.mass
    # -skew(S_t) in the (v, omega) block, its transpose below
    out[0, 4] = st2
    out[0, 5] = -st1
    out[1, 3] = -st2
    out[1, 5] = st0
    out[2, 3] = st1
    out[2, 4] = -st0
    for i in range(3):
        for j in range(3):
            out[3 + j, i] = out[i, 3 + j]
    deformed_inertia(body, q, cq, out[3:6, 3:6])
    for k in range(n):
        for i in range(3):
            out[i, 6 + k] = body.modal_first_moment[i, k]
            out[6 + k, i] = body.modal_first_moment[i, k]
        out[3, 6 + k] = cq[1, 2, k] - cq[2, 1, k]
        out[4, 6 + k] = cq[2, 0, k] - cq[0, 2, k]
        out[5, 6 + k] = cq[0, 1, k] - cq[1, 0, k]
        for a in range(3):
            out[6 + k, 3 + a] = out[3 + a, 6 + k]
        for m in range(n):
            out[6 + k, 6 + m] = body.modal_mass[k, m]


@njit(cache=True, _nrt=False)
def ffrf_body_quadratic_velocity(body, q, v, omega, qdot, out):
    """Quadratic velocity vector Q_bar_v(q, w) in the body-frame quasi-velocities.

    body FfrfBody; q (n,); v (3,) origin velocity, body frame, m/s; omega (3,) angular velocity,
    body frame, rad/s; qdot (n,); out (6 + n,) written: [force (N), moment about the origin (N m),
    modal forces] that move to the right-hand side of M_bar w_dot = Q_bar_v + Q_bar_e
    (`_body_quadratic_velocity`).
    """
    cq = body.work_coupling
    deformed_coupling(body, q, cq)
    deformed_inertia(body, q, cq, body.work_inertia)
    _body_quadratic_velocity(body, q, cq, body.work_inertia, v, omega, qdot, out)


@njit(cache=True, inline="always")
def _body_quadratic_velocity(body, q, cq, inertia, v, omega, qdot, out):
    """Q_bar_v of `ffrf_body_quadratic_velocity` from the deformed coupling cq (3, 3, n) and
    inertia (3, 3) at q (`deformed_coupling`, `deformed_inertia`), which M_bar(q) shares.
        force   -(m omega x v + omega x (omega x S_t) + 2 omega x Sbar q_dot)
        moment  -(S_t x (omega x v) + omega x I_bar omega + 2 (tr(Ch) omega - Ch^T omega))
        modal_k -(Sbar_k . (omega x v) + omega^T Cq_k omega - |omega|^2 tr Cq_k
                  + sum_l 2 omega . int rho Phi_l x Phi_k q_dot_l)
    with Ch = sum_k q_dot_k Cq_k: the Coriolis term of the modes is the last one, skew in (k, l).
    """
    n = q.shape[0]
    w0 = omega[0]
    w1 = omega[1]
    w2 = omega[2]
    # S_t and Sbar q_dot
    st0 = body.first_moment[0]
    st1 = body.first_moment[1]
    st2 = body.first_moment[2]
    sd0 = 0.0
    sd1 = 0.0
    sd2 = 0.0
    for k in range(n):
        st0 += body.modal_first_moment[0, k] * q[k]
        st1 += body.modal_first_moment[1, k] * q[k]
        st2 += body.modal_first_moment[2, k] * q[k]
        sd0 += body.modal_first_moment[0, k] * qdot[k]
        sd1 += body.modal_first_moment[1, k] * qdot[k]
        sd2 += body.modal_first_moment[2, k] * qdot[k]
    # omega x v
    wv0 = w1 * v[2] - w2 * v[1]
    wv1 = w2 * v[0] - w0 * v[2]
    wv2 = w0 * v[1] - w1 * v[0]
    # omega x S_t, then omega x (omega x S_t)
    ws0 = w1 * st2 - w2 * st1
    ws1 = w2 * st0 - w0 * st2
    ws2 = w0 * st1 - w1 * st0
    wws0 = w1 * ws2 - w2 * ws1
    wws1 = w2 * ws0 - w0 * ws2
    wws2 = w0 * ws1 - w1 * ws0
    # omega x Sbar q_dot
    wd0 = w1 * sd2 - w2 * sd1
    wd1 = w2 * sd0 - w0 * sd2
    wd2 = w0 * sd1 - w1 * sd0
    out[0] = -(body.mass * wv0 + wws0 + 2.0 * wd0)
    out[1] = -(body.mass * wv1 + wws1 + 2.0 * wd1)
    out[2] = -(body.mass * wv2 + wws2 + 2.0 * wd2)

    iw0 = inertia[0, 0] * w0 + inertia[0, 1] * w1 + inertia[0, 2] * w2
    iw1 = inertia[1, 0] * w0 + inertia[1, 1] * w1 + inertia[1, 2] * w2
    iw2 = inertia[2, 0] * w0 + inertia[2, 1] * w1 + inertia[2, 2] * w2
    gyro0 = w1 * iw2 - w2 * iw1
    gyro1 = w2 * iw0 - w0 * iw2
    gyro2 = w0 * iw1 - w1 * iw0
    swv0 = st1 * wv2 - st2 * wv1
    swv1 = st2 * wv0 - st0 * wv2
    swv2 = st0 * wv1 - st1 * wv0
    # Ch = sum_k q_dot_k Cq_k; Ch[b, c] = int rho u_bar_b (Phi q_dot)_c
    trace_ch = 0.0
    cht0 = 0.0
    cht1 = 0.0
    cht2 = 0.0
    for k in range(n):
        qd = qdot[k]
        trace_ch += qd * (cq[0, 0, k] + cq[1, 1, k] + cq[2, 2, k])
        cht0 += qd * (cq[0, 0, k] * w0 + cq[1, 0, k] * w1 + cq[2, 0, k] * w2)
        cht1 += qd * (cq[0, 1, k] * w0 + cq[1, 1, k] * w1 + cq[2, 1, k] * w2)
        cht2 += qd * (cq[0, 2, k] * w0 + cq[1, 2, k] * w1 + cq[2, 2, k] * w2)
    out[3] = -(swv0 + gyro0 + 2.0 * (trace_ch * w0 - cht0))
    out[4] = -(swv1 + gyro1 + 2.0 * (trace_ch * w1 - cht1))
    out[5] = -(swv2 + gyro2 + 2.0 * (trace_ch * w2 - cht2))

    omega_squared = w0 * w0 + w1 * w1 + w2 * w2
    for k in range(n):
        transport = (body.modal_first_moment[0, k] * wv0 + body.modal_first_moment[1, k] * wv1
                     + body.modal_first_moment[2, k] * wv2)
        centrifugal = 0.0
        for a in range(3):
            for b in range(3):
                centrifugal += omega[a] * cq[a, b, k] * omega[b]
        centrifugal -= omega_squared * (cq[0, 0, k] + cq[1, 1, k] + cq[2, 2, k])
        coriolis = 0.0
        for m in range(n):
            e = body.modal_second_moment[m, k]
            coriolis += qdot[m] * (w0 * (e[1, 2] - e[2, 1]) + w1 * (e[2, 0] - e[0, 2])
                                   + w2 * (e[0, 1] - e[1, 0]))
        out[6 + k] = -(transport + centrifugal + 2.0 * coriolis)


@njit(cache=True, inline="always")
def modal_elastic_force(body, q, qdot, spin, out):
    """Elastic and damping forces of the modes, -(K + spin^2 K_G) q - D q_dot.

    body FfrfBody; q, qdot (n,); spin the rate about the axle (rad/s; a wheelset's spin
    coordinate rate); out (n,) written, N per unit q. K and D diagonal, K_G the geometric
    stiffness of the centrifugal prestress (fe2modal/stiffening.py), which grows with spin^2.
    """
    n = q.shape[0]
    spin2 = spin * spin
    for k in range(n):
        stiffening = 0.0
        for m in range(n):
            stiffening += body.geometric_stiffness[k, m] * q[m]
        out[k] = -body.modal_stiffness[k] * q[k] - spin2 * stiffening - body.modal_damping[k] * qdot[k]


# ---------------------------------------------------------------------------------------------
# Wheelset coordinates [R, phi, theta, psi, q], A = Rz(psi) Rx(phi) Ry(theta)


@njit(cache=True, inline="always")
def rotation_matrix(phi, theta, psi, out):
    """Orientation A = Rz(psi) Rx(phi) Ry(theta) (docs/user-guide.md, Conventions): roll phi, spin theta,
    yaw psi in rad; out (3, 3) written, body frame -> inertial frame."""
    cf, sf = np.cos(phi), np.sin(phi)
    ct, st = np.cos(theta), np.sin(theta)
    cp, sp = np.cos(psi), np.sin(psi)
    # Rz Rx
    a00, a01, a02 = cp, -sp * cf, sp * sf
    a10, a11, a12 = sp, cp * cf, -cp * sf
    a20, a21, a22 = 0.0, sf, cf
    # (Rz Rx) Ry, Ry = [[ct, 0, st], [0, 1, 0], [-st, 0, ct]]
    out[0, 0] = a00 * ct - a02 * st
    out[0, 1] = a01
    out[0, 2] = a00 * st + a02 * ct
    out[1, 0] = a10 * ct - a12 * st
    out[1, 1] = a11
    out[1, 2] = a10 * st + a12 * ct
    out[2, 0] = a20 * ct - a22 * st
    out[2, 1] = a21
    out[2, 2] = a20 * st + a22 * ct


@njit(cache=True, inline="always")
def angular_velocity_matrix(phi, theta, out):
    """G_bar with omega_body = G_bar [phi_dot, theta_dot, psi_dot] for A = Rz(psi) Rx(phi) Ry(theta)
    (the matrix of paper eq. 10 for this angle order); phi, theta in rad; out (3, 3) written."""
    cf, sf = np.cos(phi), np.sin(phi)
    ct, st = np.cos(theta), np.sin(theta)
    out[0, 0] = ct
    out[0, 1] = 0.0
    out[0, 2] = -st * cf
    out[1, 0] = 0.0
    out[1, 1] = 1.0
    out[1, 2] = sf
    out[2, 0] = st
    out[2, 1] = 0.0
    out[2, 2] = ct * cf


@njit(cache=True, _nrt=False)
def ffrf_inertia(body, x, xdot, a, g, mass_out, qv_out, with_mass):
    """Mass matrix and quadratic velocity vector of the wheelset coordinates
    x = [R (3), phi, theta, psi, q], both from one M_bar(q).

    body FfrfBody; x, xdot (6 + n,) (m, rad, modal and their rates); a, g (3, 3) written with
    A and G_bar; mass_out (6 + n, 6 + n) written when ``with_mass`` (kg, kg m, kg m^2),
    untouched otherwise; qv_out (6 + n,) written (N, N m per rad, modal forces).
    With L = blockdiag(A^T, G_bar, I) (v = A^T R_dot, omega = G_bar angle rates):
        M = L^T M_bar L,   Q_v = L^T (Q_bar_v - M_bar L_dot x_dot),
    L_dot x_dot = [-omega x v, G_bar_dot angle rates, 0].
    """
    # the angles read once: the compiler then takes each sine and cosine once for A, G_bar
    # and G_bar_dot
    phi, theta, psi = x[3], x[4], x[5]
    rotation_matrix(phi, theta, psi, a)
    angular_velocity_matrix(phi, theta, g)
    mbar = body.work_mass
    # also leaves the deformed coupling at q in body.work_coupling, which Q_bar_v takes
    ffrf_body_mass_matrix(body, x[6:], mbar)
    if with_mass:
        _mass_in_coordinates(mbar, a, g, mass_out)
    _quadratic_velocity_in_coordinates(body, x, xdot, phi, theta, a, g, mbar, qv_out)


@njit(cache=True, inline="always")
def _mass_in_coordinates(mbar, a, g, out):
    """out = L^T M_bar L (`ffrf_inertia`)."""
    size = mbar.shape[0]
    # rows: out = L^T M_bar (A on the translation rows, G_bar^T on the angle rows)
    for j in range(size):
        t0, t1, t2 = mbar[0, j], mbar[1, j], mbar[2, j]
        r0, r1, r2 = mbar[3, j], mbar[4, j], mbar[5, j]
        for i in range(3):
            out[i, j] = a[i, 0] * t0 + a[i, 1] * t1 + a[i, 2] * t2
            out[3 + i, j] = g[0, i] * r0 + g[1, i] * r1 + g[2, i] * r2
        for i in range(6, size):
            out[i, j] = mbar[i, j]
    # columns: out = (L^T M_bar) L (A^T on the translation columns, G_bar on the angle columns)
    for i in range(size):
        t0, t1, t2 = out[i, 0], out[i, 1], out[i, 2]
        r0, r1, r2 = out[i, 3], out[i, 4], out[i, 5]
        for j in range(3):
            out[i, j] = t0 * a[j, 0] + t1 * a[j, 1] + t2 * a[j, 2]
            out[i, 3 + j] = r0 * g[0, j] + r1 * g[1, j] + r2 * g[2, j]


@njit(cache=True, inline="always")
def _quadratic_velocity_in_coordinates(body, x, xdot, phi, theta, a, g, mbar, out):
    """out = L^T (Q_bar_v - M_bar L_dot x_dot) (`ffrf_inertia`), the roll phi and spin theta
    of x, M_bar and the deformed coupling (body.work_coupling) at x's modal coordinates given."""
    size = x.shape[0]
    v = body.work_velocity
    omega = body.work_omega
    for i in range(3):
        v[i] = a[0, i] * xdot[0] + a[1, i] * xdot[1] + a[2, i] * xdot[2]
        omega[i] = g[i, 0] * xdot[3] + g[i, 1] * xdot[4] + g[i, 2] * xdot[5]
    _body_quadratic_velocity(body, x[6:], body.work_coupling, mbar[3:6, 3:6], v, omega,
                             xdot[6:], out)

    phi_dot, theta_dot, psi_dot = xdot[3], xdot[4], xdot[5]
    cf, sf = np.cos(phi), np.sin(phi)
    ct, st = np.cos(theta), np.sin(theta)
    lx = body.work_vector
    lx[0] = -(omega[1] * v[2] - omega[2] * v[1])
    lx[1] = -(omega[2] * v[0] - omega[0] * v[2])
    lx[2] = -(omega[0] * v[1] - omega[1] * v[0])
    lx[3] = -st * theta_dot * phi_dot + (-ct * theta_dot * cf + st * sf * phi_dot) * psi_dot
    lx[4] = cf * phi_dot * psi_dot
    lx[5] = ct * theta_dot * phi_dot + (-st * theta_dot * cf - ct * sf * phi_dot) * psi_dot
    for k in range(6, size):
        lx[k] = 0.0
    for i in range(size):
        value = 0.0
        for j in range(6):
            value += mbar[i, j] * lx[j]
        out[i] -= value
    t0, t1, t2 = out[0], out[1], out[2]
    r0, r1, r2 = out[3], out[4], out[5]
    for i in range(3):
        out[i] = a[i, 0] * t0 + a[i, 1] * t1 + a[i, 2] * t2
        out[3 + i] = g[0, i] * r0 + g[1, i] * r1 + g[2, i] * r2


# ---------------------------------------------------------------------------------------------
# The deformation standing in the yaw-roll frame (wheelset model "flexible-nonrotating")
#
# The simplification of flexible-wheelset models that take the modes of the wheelset at rest
# and let the rigid wheelset spin through them (docs/references.md [Chaar 2006]; the model of
# docs/references.md [Sun 2024], eqs. 2, 5 and 14, turns them with it): the deformation Phi q
# is held in the frame A' = Rz(psi) Rx(phi), the wheelset's without the spin angle, and the
# spin moves the material as a rigid body only. Its kinetic energy, with P setting the spin
# angle and rate to zero and T_rig the energy of the undeformed body (q = q_dot = 0),
#
#     T = T_ffrf(P x, P x_dot) + T_rig(x, x_dot) - T_rig(P x, P x_dot),
#
# is the FFRF energy of a body whose frame does not spin plus the spinning rigid body's share:
# the modes see no spin (no Coriolis coupling 2 omega x Phi q_dot of a bending pair, no spin
# softening omega x (omega x Phi q), no centrifugal load and no stress stiffening K_G), and the
# rigid coordinates keep the rigid wheelset's gyroscopic moments. Lagrange's equations of each
# term are the FFRF ones evaluated at its own coordinates, P x having no spin coordinate.


@njit(cache=True)
def _standing_coordinates(x, frame, rigid):
    """frame = P x (spin angle or rate zeroed), rigid = x without its modal part."""
    for i in range(x.shape[0]):
        frame[i] = x[i]
        rigid[i] = x[i] if i < 6 else 0.0
    frame[4] = 0.0


@njit(cache=True, _nrt=False)
def standing_inertia(body, x, xdot, a, g, mass_out, qv_out, with_mass):
    """Mass matrix (``with_mass``) and quadratic velocity vector (6 + n) of the wheelset
    coordinates x with the deformation standing in the yaw-roll frame (see above;
    `ffrf_inertia` for the arguments): the FFRF terms at P x without their spin row and
    column, plus the undeformed body's at x, minus the undeformed body's at P x without
    their spin row and column."""
    size = x.shape[0]
    frame, frame_rate = body.work_state[0, :size], body.work_state[1, :size]
    rigid, rigid_rate = body.work_state[2, :size], body.work_state[3, :size]
    _standing_coordinates(x, frame, rigid)
    _standing_coordinates(xdot, frame_rate, rigid_rate)
    ffrf_inertia(body, frame, frame_rate, a, g, mass_out, qv_out, with_mass)
    qv_out[4] = 0.0
    if with_mass:
        for i in range(size):
            mass_out[4, i] = 0.0
            mass_out[i, 4] = 0.0
    block, extra = body.work_block[:size, :size], body.work_rigid[:size]
    ffrf_inertia(body, rigid, rigid_rate, a, g, block, extra, with_mass)
    for i in range(6):
        qv_out[i] += extra[i]
        if with_mass:
            for j in range(6):
                mass_out[i, j] += block[i, j]
    rigid[4] = 0.0
    rigid_rate[4] = 0.0
    ffrf_inertia(body, rigid, rigid_rate, a, g, block, extra, with_mass)
    for i in range(6):
        if i == 4:
            continue
        qv_out[i] -= extra[i]
        if with_mass:
            for j in range(6):
                if j != 4:
                    mass_out[i, j] -= block[i, j]


# ---------------------------------------------------------------------------------------------
# Energy


@njit(cache=True)
def jacobi_integral(body, omega, q, qdot):
    """Jacobi integral of the modal motion in a frame turning at the constant rate omega, J.

    body FfrfBody; omega (3,) body-frame angular velocity of the frame, rad/s (held constant,
    frame origin at rest); q, qdot (n,). Returns
        h = 1/2 q_dot^T m_ff q_dot + 1/2 q^T (K + omega_y^2 K_G) q - 1/2 omega^T (I_bar(q) - I_bar(0)) omega,
    kinetic energy of the relative motion plus strain energy (with the centrifugal stress
    stiffening of the spin omega_y about the axle) minus the change of the kinetic energy of the
    frame motion by the deformation (its q q part is the spin softening, its linear part the
    centrifugal load); zero for the undeformed body at rest in the frame. Conserved
    without damping and external forces (Lanczos, The Variational Principles of Mechanics,
    ch. V.8): the Coriolis term does no work.
    """
    n = q.shape[0]
    kinetic = 0.0
    strain = 0.0
    for k in range(n):
        strain += 0.5 * body.modal_stiffness[k] * q[k] * q[k]
        for m in range(n):
            kinetic += 0.5 * qdot[k] * body.modal_mass[k, m] * qdot[m]
            strain += 0.5 * omega[1] * omega[1] * q[k] * body.geometric_stiffness[k, m] * q[m]
    cq = body.work_coupling
    deformed_coupling(body, q, cq)
    inertia = body.work_inertia
    deformed_inertia(body, q, cq, inertia)
    s2 = body.second_moment
    trace = s2[0, 0] + s2[1, 1] + s2[2, 2]
    frame = 0.0
    for i in range(3):
        for j in range(3):
            undeformed = (trace if i == j else 0.0) - s2[i, j]
            frame += 0.5 * omega[i] * (inertia[i, j] - undeformed) * omega[j]
    return kinetic + strain - frame
